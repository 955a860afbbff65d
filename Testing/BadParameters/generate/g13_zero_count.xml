<?xml version="1.0" ?>
<!-- corpus (pssm-generate): no shapes at all.
     expect-line: 6
     expect: tag <count> value 0 is out of range (must be [1, 100000]) -->
<family>ellipsoid</family>
<count>0</count>
