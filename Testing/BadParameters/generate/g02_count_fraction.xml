<?xml version="1.0" ?>
<!-- corpus (pssm-generate): a fractional shape count.
     expect-line: 6
     expect: tag <count> expects an integer, got '2.5' -->
<family>ellipsoid</family>
<count>2.5</count>
