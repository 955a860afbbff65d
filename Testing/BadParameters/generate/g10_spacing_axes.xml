<?xml version="1.0" ?>
<!-- corpus (pssm-generate): two spacings for a 3D family.
     expect-line: 7
     expect: tag <spacing> has 2 values; expected 1 or 3 for a 3D family -->
<family>ellipsoid</family>
<count>3</count>
<spacing>1 1</spacing>
