<!-- expect 3 finger_pitch -->
<family>fingers_2d</family>
<finger_pitch>12</finger_pitch>
