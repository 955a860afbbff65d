<!-- expect 4 time_points -->
<family>longitudinal_torus</family>
<count>4</count>
<time_points>3 3</time_points>
