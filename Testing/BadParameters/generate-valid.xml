<?xml version="1.0" ?>
<!-- The control for the generate corpus: a valid file that pssm-generate accepts (exit 0). -->
<family>sphere</family>
<sphere_radii>4 5</sphere_radii>
<padding>2</padding>
<ground_truth_points>8</ground_truth_points>
