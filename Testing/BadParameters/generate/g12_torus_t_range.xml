<?xml version="1.0" ?>
<!-- corpus (pssm-generate): an empty range for the explanatory variable.
     expect-line: 8
     expect: tag <t_max> must be larger than <t_min> -->
<family>torus</family>
<count>5</count>
<t_min>1</t_min>
<t_max>0</t_max>
