<!-- Chapter 3: 40 tori whose radii depend linearly on t, noise for an F-test p-value of 0.1. -->
<family>torus</family>
<count>40</count>
<p_value>0.1</p_value>
<ground_truth_points>256</ground_truth_points>
<!-- the dissertation matches the target R^2 in the generated set, not only in expectation -->
<torus_exact_r2>1</torus_exact_r2>
