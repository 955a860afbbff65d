<?xml version="1.0" ?>
<!-- The README's default cohort: 12 ellipsoids in two groups of 6 whose first (x) radius
     differs in mean (group 0: U(12, 16), group 1: U(16, 20)); the other two radii are drawn
     from the same ranges in both groups. 1 mm voxels on an automatic grid (about 49 x 35 x 27).
     Run: pssm-generate Examples/default/generate.xml --output-dir out/cohort -->
<family>ellipsoid</family>
<count>12</count>
<groups>2</groups>
<seed>2026</seed>
<ellipsoid_radius_min>12 10 7   16 10 7</ellipsoid_radius_min>
<ellipsoid_radius_max>16 13 9   20 13 9</ellipsoid_radius_max>
<spacing>1</spacing>
<padding>4</padding>
<ground_truth_points>256</ground_truth_points>
<write_particles>1</write_particles>
<write_meshes>0</write_meshes>
