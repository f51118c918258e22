<?xml version="1.0" encoding="UTF-8"?>
<!-- Corner buildings of the T junction: static occluders (read through the polygon API). -->
<additional>
    <poly id="building_sw" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="-70.00,-70.00 -18.00,-70.00 -18.00,-14.00 -70.00,-14.00"/>
    <poly id="building_se" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="18.00,-70.00 70.00,-70.00 70.00,-14.00 18.00,-14.00"/>
    <poly id="building_n" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="-70.00,9.00 70.00,9.00 70.00,40.00 -70.00,40.00"/>
</additional>
