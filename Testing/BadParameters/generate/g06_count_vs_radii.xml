<?xml version="1.0" ?>
<!-- corpus (pssm-generate): the count disagrees with the list of sphere radii.
     expect-line: 7
     expect: tag <count> is 4 but <sphere_radii> has 3 radii -->
<family>sphere</family>
<sphere_radii>5 10 15</sphere_radii>
<count>4</count>
