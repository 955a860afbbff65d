<!-- expect 3 spacing -->
<family>box_bump_2d</family>
<spacing>1 1 1</spacing>
