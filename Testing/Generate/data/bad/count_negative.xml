<!-- expect 2 count -->
<count>-3</count>
