<!-- Chapter 4, test for group differences: two groups of 11 individuals at times 0, 0.5, 1,
     b ~ N(0, 0.3), e ~ N(0, 0.1); group 0 has no slope, group 1 has an r slope of 3. -->
<family>longitudinal_torus</family>
<count>22</count>
<groups>2</groups>
<time_points>3</time_points>
<time_values>0 0.5 1</time_values>
<random_effect_sd>0.3</random_effect_sd>
<error_sd>0.1</error_sd>
<fixed_effects_major>0 30   0 30</fixed_effects_major>
<fixed_effects_minor>0 15   3 15</fixed_effects_minor>
