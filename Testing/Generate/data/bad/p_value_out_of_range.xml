<!-- expect 4 p_value -->
<family>torus</family>
<count>40</count>
<p_value>1.5</p_value>
