<!-- expect 5 bump_range -->
<family>box_bump_3d</family>
<box_size>20 20 10</box_size>
<bump_radius>4</bump_radius>
<bump_range>8</bump_range>
