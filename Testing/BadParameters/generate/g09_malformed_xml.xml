<?xml version="1.0" ?>
<!-- corpus (pssm-generate): an unclosed tag.
     expect-line: 6
     expect: malformed XML -->
<family>ellipsoid</family>
<count>3
<seed>4</seed>
