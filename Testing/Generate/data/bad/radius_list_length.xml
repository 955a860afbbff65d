<!-- expect 4 ellipsoid_radius_min -->
<family>ellipsoid</family>
<groups>2</groups>
<ellipsoid_radius_min>10 8</ellipsoid_radius_min>
