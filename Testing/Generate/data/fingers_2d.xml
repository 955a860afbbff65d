<!-- Issue 9: 15 hand-like outlines (a palm with 4 fingers whose lengths, radii and spread angles
     vary), 256 ground-truth points each, on a 232 x 304 pixel grid (0.5 mm). -->
<family>fingers_2d</family>
<count>15</count>
<seed>1</seed>
<spacing>0.5</spacing>
<ground_truth_points>256</ground_truth_points>
