<!-- Chapter 4, test of model significance: 11 individuals at 3 time points, X ~ U(2, 10),
     b ~ N(0, 0.4), e ~ N(0, 0.3), fixed effects R (2, 30), r (-1, 15). -->
<family>longitudinal_torus</family>
<count>11</count>
<time_points>3</time_points>
<time_min>2</time_min>
<time_max>10</time_max>
<random_effect_sd>0.4</random_effect_sd>
<error_sd>0.3</error_sd>
<fixed_effects_major>2 30</fixed_effects_major>
<fixed_effects_minor>-1 15</fixed_effects_minor>
