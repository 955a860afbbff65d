<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a decimal comma in a list of numbers.
     expect-line: 7
     expect: tag <spacing> expects numbers, got '0,5' -->
<family>ellipsoid</family>
<count>3</count>
<spacing>0,5</spacing>
