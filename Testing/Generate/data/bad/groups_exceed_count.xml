<!-- expect 4 groups -->
<family>ellipsoid</family>
<count>3</count>
<groups>4</groups>
