<!-- expect 3 finger_count -->
<family>fingers_3d</family>
<finger_count>6</finger_count>
