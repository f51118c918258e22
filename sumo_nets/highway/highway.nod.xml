<?xml version="1.0" encoding="UTF-8"?>
<!-- A one-way motorway carriageway west to east (the ego's direction) with an on-ramp that
     joins as an acceleration lane (lane 0 of M2A, merging into the right lane over the taper
     at A) and an off-ramp that leaves from the right lane at D. -->
<nodes>
    <node id="W" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="M" x="600.00" y="0.00" z="0.00" type="priority"/>
    <!-- A: the taper where the acceleration lane ends, 100 m long: its outline spans x = 800-900
         across the carriageway, so every lane runs through it on a 100 m internal lane -->
    <node id="A" x="850.00" y="0.00" z="0.00" type="priority" shape="800.00,0.00 800.00,-14.00 900.00,-10.50 900.00,0.00"/>
    <node id="D" x="1550.00" y="0.00" z="0.00" type="priority"/>
    <node id="E" x="2000.00" y="0.00" z="0.00" type="priority"/>
    <node id="R" x="300.00" y="-60.00" z="0.00" type="priority"/>
    <node id="X" x="1800.00" y="-60.00" z="0.00" type="priority"/>
</nodes>
