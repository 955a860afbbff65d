<?xml version="1.0" ?>
<!-- corpus (pssm-generate): the seed is given twice.
     expect-line: 8
     expect: duplicated tag <seed> (first given on line 6) -->
<family>ellipsoid</family>
<seed>1</seed>
<count>3</count>
<seed>2</seed>
