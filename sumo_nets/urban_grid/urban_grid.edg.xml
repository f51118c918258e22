<?xml version="1.0" encoding="UTF-8"?>
<!-- Two-way streets, one 3.5 m lane each way at 13.89 m/s (50 km/h), named <from><to>.
     Row 1 (y = 100) has priority 3, row 0 priority 2, every other street 1. -->
<edges>
    <edge id="A0B0" from="A0" to="B0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="B0A0" from="B0" to="A0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="B0C0" from="B0" to="C0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="C0B0" from="C0" to="B0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="C0D0" from="C0" to="D0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="D0C0" from="D0" to="C0" numLanes="1" speed="13.89" width="3.50" priority="2"/>
    <edge id="A1B1" from="A1" to="B1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="B1A1" from="B1" to="A1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="B1C1" from="B1" to="C1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="C1B1" from="C1" to="B1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="C1D1" from="C1" to="D1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="D1C1" from="D1" to="C1" numLanes="1" speed="13.89" width="3.50" priority="3"/>
    <edge id="A2B2" from="A2" to="B2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B2A2" from="B2" to="A2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B2C2" from="B2" to="C2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C2B2" from="C2" to="B2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C2D2" from="C2" to="D2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D2C2" from="D2" to="C2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A3B3" from="A3" to="B3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B3A3" from="B3" to="A3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B3C3" from="B3" to="C3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C3B3" from="C3" to="B3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C3D3" from="C3" to="D3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D3C3" from="D3" to="C3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A0A1" from="A0" to="A1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A1A0" from="A1" to="A0" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A1A2" from="A1" to="A2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A2A1" from="A2" to="A1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A2A3" from="A2" to="A3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="A3A2" from="A3" to="A2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B0B1" from="B0" to="B1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B1B0" from="B1" to="B0" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B1B2" from="B1" to="B2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B2B1" from="B2" to="B1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B2B3" from="B2" to="B3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="B3B2" from="B3" to="B2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C0C1" from="C0" to="C1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C1C0" from="C1" to="C0" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C1C2" from="C1" to="C2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C2C1" from="C2" to="C1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C2C3" from="C2" to="C3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="C3C2" from="C3" to="C2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D0D1" from="D0" to="D1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D1D0" from="D1" to="D0" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D1D2" from="D1" to="D2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D2D1" from="D2" to="D1" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D2D3" from="D2" to="D3" numLanes="1" speed="13.89" width="3.50" priority="1"/>
    <edge id="D3D2" from="D3" to="D2" numLanes="1" speed="13.89" width="3.50" priority="1"/>
</edges>
