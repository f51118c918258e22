<?xml version="1.0" encoding="UTF-8"?>
<!-- corner buildings: static occluders -->
<additional>
    <poly id="building_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1" shape="8.00,-8.00 8.00,-48.00 48.00,-48.00 48.00,-8.00"/>
    <poly id="building_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1" shape="8.00,8.00 48.00,8.00 48.00,48.00 8.00,48.00"/>
    <poly id="building_2" type="building" color="0.6,0.6,0.6" fill="1" layer="1" shape="-8.00,8.00 -8.00,48.00 -48.00,48.00 -48.00,8.00"/>
    <poly id="building_3" type="building" color="0.6,0.6,0.6" fill="1" layer="1" shape="-8.00,-8.00 -48.00,-8.00 -48.00,-48.00 -8.00,-48.00"/>
</additional>
