<?xml version="1.0" ?>
<!-- corpus (pssm-generate): an ellipsoid radius range whose upper bound is below its lower bound.
     expect-line: 8
     expect: tag <ellipsoid_radius_max> value 7 is below the matching <ellipsoid_radius_min> 9 -->
<family>ellipsoid</family>
<count>3</count>
<ellipsoid_radius_min>10 8 9</ellipsoid_radius_min>
<ellipsoid_radius_max>12 10 7</ellipsoid_radius_max>
