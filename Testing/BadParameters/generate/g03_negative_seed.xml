<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a negative seed.
     expect-line: 7
     expect: tag <seed> value -1 is out of range (must be >= 0) -->
<family>ellipsoid</family>
<count>3</count>
<seed>-1</seed>
