<!-- expect 3 finger_radius -->
<family>fingers_3d</family>
<finger_radius>-1 5</finger_radius>
