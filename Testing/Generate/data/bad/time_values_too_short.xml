<!-- expect 4 time_values -->
<family>longitudinal_torus</family>
<time_points>3</time_points>
<time_values>0 0.5</time_values>
