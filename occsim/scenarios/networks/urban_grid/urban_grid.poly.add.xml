<?xml version="1.0" encoding="UTF-8"?>
<!-- Buildings of the urban grid: static occluders, read through the polygon API. Every block
     has buildings set back 3-8 m from the kerb (the road edge, 3.5 m from the street axis), the
     setback different on each side; block Xj lies east of column X and north of row j (block B1
     between nodes B1, C1, C2, B2); the blocks of rows 0 and 1 are split by a 6 m gap. -->
<additional>
    <poly id="building_A0_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="11.00,9.90 40.10,9.90 40.10,89.00 11.00,89.00"/>
    <poly id="building_A0_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="46.10,9.90 89.70,9.90 89.70,89.00 46.10,89.00"/>
    <!-- block A0: setbacks west 7.5, south 6.4, east 6.8, north 7.5 m -->
    <poly id="building_B0_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="109.70,11.00 136.50,11.00 136.50,90.60 109.70,90.60"/>
    <poly id="building_B0_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="142.50,11.00 189.10,11.00 189.10,90.60 142.50,90.60"/>
    <!-- block B0: setbacks west 6.2, south 7.5, east 7.4, north 5.9 m -->
    <poly id="building_C0_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="208.60,11.50 261.30,11.50 261.30,91.90 208.60,91.90"/>
    <poly id="building_C0_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="267.30,11.50 293.00,11.50 293.00,91.90 267.30,91.90"/>
    <!-- block C0: setbacks west 5.1, south 8.0, east 3.5, north 4.6 m -->
    <poly id="building_A1_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="8.70,107.50 42.40,107.50 42.40,189.00 8.70,189.00"/>
    <poly id="building_A1_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="48.40,107.50 91.90,107.50 91.90,189.00 48.40,189.00"/>
    <!-- block A1: setbacks west 5.2, south 4.0, east 4.6, north 7.5 m -->
    <poly id="building_B1_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="108.60,109.60 133.50,109.60 133.50,191.00 108.60,191.00"/>
    <poly id="building_B1_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="139.50,109.60 189.50,109.60 189.50,191.00 139.50,191.00"/>
    <!-- block B1: setbacks west 5.1, south 6.1, east 7.0, north 5.5 m -->
    <poly id="building_C1_0" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="209.40,106.70 254.00,106.70 254.00,192.50 209.40,192.50"/>
    <poly id="building_C1_1" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="260.00,106.70 293.00,106.70 293.00,192.50 260.00,192.50"/>
    <!-- block C1: setbacks west 5.9, south 3.2, east 3.5, north 4.0 m -->
    <poly id="building_A2" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="7.90,210.00 92.70,210.00 92.70,292.90 7.90,292.90"/>
    <!-- block A2: setbacks west 4.4, south 6.5, east 3.8, north 3.6 m -->
    <poly id="building_B2" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="106.60,210.00 189.20,210.00 189.20,292.40 106.60,292.40"/>
    <!-- block B2: setbacks west 3.1, south 6.5, east 7.3, north 4.1 m -->
    <poly id="building_C2" type="building" color="0.6,0.6,0.6" fill="1" layer="1"
          shape="207.70,206.60 290.30,206.60 290.30,292.00 207.70,292.00"/>
    <!-- block C2: setbacks west 4.2, south 3.1, east 6.2, north 4.5 m -->
</additional>
