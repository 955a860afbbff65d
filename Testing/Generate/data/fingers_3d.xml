<!-- Issue 9: 15 hands in 3D (a rounded slab palm with 4 capsule fingers whose lengths, radii and
     spread angles vary), about 256 ground-truth points each, at 1 mm. -->
<family>fingers_3d</family>
<count>15</count>
<seed>1</seed>
<spacing>1</spacing>
<ground_truth_points>256</ground_truth_points>
