<!-- Chapter 5: 10 coffee beans, one slot, position ~ U[-B/3, B/3], width ~ N(8, 2). -->
<family>coffee_bean</family>
<count>10</count>
<slots>1</slots>
<slot_width_mean>8</slot_width_mean>
<slot_width_sd>2</slot_width_sd>
