<?xml version="1.0" encoding="UTF-8"?>
<!-- One carriageway (the ego's direction; the game needs no opposite one): three lanes on the
     motorway (30 m/s), one on the ramps (20 m/s). M2A is the acceleration section: the on-ramp's
     lane continues as its lane 0 and merges into the right lane over the taper at A. -->
<edges>
    <edge id="W2M" from="W" to="M" numLanes="3" speed="30.00" width="3.50" priority="3"/>
    <edge id="M2A" from="M" to="A" numLanes="4" speed="30.00" width="3.50" priority="3"/>
    <edge id="A2D" from="A" to="D" numLanes="3" speed="30.00" width="3.50" priority="3"/>
    <edge id="D2E" from="D" to="E" numLanes="3" speed="30.00" width="3.50" priority="3"/>
    <edge id="R2M" from="R" to="M" numLanes="1" speed="20.00" width="3.50" priority="1"
          shape="300.00,-60.00 450.00,-25.00 540.00,-10.50 600.00,-10.50"/>
    <edge id="D2X" from="D" to="X" numLanes="1" speed="20.00" width="3.50" priority="1"
          shape="1550.00,-10.50 1620.00,-10.50 1700.00,-25.00 1800.00,-60.00"/>
</edges>
