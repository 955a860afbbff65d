<!-- expect 4 finger_blend_radius -->
<family>fingers_2d</family>
<finger_min_gap>2</finger_min_gap>
<finger_blend_radius>1</finger_blend_radius>
