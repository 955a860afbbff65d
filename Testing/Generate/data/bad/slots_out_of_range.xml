<!-- expect 3 slots -->
<family>coffee_bean</family>
<slots>3</slots>
