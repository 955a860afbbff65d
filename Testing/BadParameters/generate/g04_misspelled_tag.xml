<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a misspelled tag gets the nearest known tag.
     expect-line: 6
     expect: unknown tag <sphere_radius> (did you mean <sphere_radii>?) -->
<family>sphere</family>
<sphere_radius>5 10</sphere_radius>
