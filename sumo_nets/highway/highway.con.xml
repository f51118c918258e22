<?xml version="1.0" encoding="UTF-8"?>
<!-- The on-ramp feeds the acceleration lane, which merges into the right lane over the taper at A
     (M2A_0 and M2A_1 both lead into A2D_0); the motorway keeps its three lanes throughout. -->
<connections>
    <connection from="R2M" to="M2A" fromLane="0" toLane="0"/>
    <connection from="W2M" to="M2A" fromLane="0" toLane="1"/>
    <connection from="W2M" to="M2A" fromLane="1" toLane="2"/>
    <connection from="W2M" to="M2A" fromLane="2" toLane="3"/>
    <connection from="M2A" to="A2D" fromLane="0" toLane="0"/>
    <connection from="M2A" to="A2D" fromLane="1" toLane="0"/>
    <connection from="M2A" to="A2D" fromLane="2" toLane="1"/>
    <connection from="M2A" to="A2D" fromLane="3" toLane="2"/>
    <connection from="A2D" to="D2E" fromLane="0" toLane="0"/>
    <connection from="A2D" to="D2E" fromLane="1" toLane="1"/>
    <connection from="A2D" to="D2E" fromLane="2" toLane="2"/>
    <connection from="A2D" to="D2X" fromLane="0" toLane="0"/>
</connections>
