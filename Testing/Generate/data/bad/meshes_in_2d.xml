<!-- expect 3 write_meshes -->
<family>box_bump_2d</family>
<write_meshes>1</write_meshes>
