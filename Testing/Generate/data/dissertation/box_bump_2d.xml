<!-- Chapter 1 / Cates et al.: 24 box-bump contours, one bump at a random position on the top. -->
<family>box_bump_2d</family>
<count>24</count>
<spacing>0.5</spacing>
