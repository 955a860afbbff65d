<!-- A 3D box with one bump whose position varies along x. -->
<family>box_bump_3d</family>
<count>24</count>
