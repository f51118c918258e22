<?xml version="1.0" encoding="UTF-8"?>
<!-- occsim generated junction four_way: 4 arms (S 270.0 deg x1, E 0.0 deg x1, N 90.0 deg x1, W 180.0 deg x1); ego straight; the cross road has priority -->
<edges>
    <edge id="S2J" from="S" to="J" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="J2S" from="J" to="S" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="E2J" from="E" to="J" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="J2E" from="J" to="E" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="N2J" from="N" to="J" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="J2N" from="J" to="N" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="W2J" from="W" to="J" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="J2W" from="J" to="W" numLanes="1" speed="13.89" width="3.50" priority="2"/>
</edges>
