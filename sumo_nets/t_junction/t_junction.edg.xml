<?xml version="1.0" encoding="UTF-8"?>
<!-- One lane each way everywhere; the main road has priority over the stem. -->
<edges>
    <edge id="W2J" from="W" to="J" numLanes="1" speed="15.00" width="3.50" priority="2"/>
    <edge id="J2W" from="J" to="W" numLanes="1" speed="15.00" width="3.50" priority="2"/>
    <edge id="J2E" from="J" to="E" numLanes="1" speed="15.00" width="3.50" priority="2"/>
    <edge id="E2J" from="E" to="J" numLanes="1" speed="15.00" width="3.50" priority="2"/>
    <edge id="S2J" from="S" to="J" numLanes="1" speed="15.00" width="3.50" priority="1"/>
    <edge id="J2S" from="J" to="S" numLanes="1" speed="15.00" width="3.50" priority="1"/>
</edges>
