<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17T18:40:16.410083+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="../../../../sumo_nets/highway/highway.nod.xml"/>
        <edge-files value="../../../../sumo_nets/highway/highway.edg.xml"/>
        <connection-files value="../../../../sumo_nets/highway/highway.con.xml"/>
    </input>

    <output>
        <output-file value="highway.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
        <opposites.guess value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,-60.00,2000.00,0.00" origBoundary="0.00,-60.00,2000.00,0.00" projParameter="!"/>

    <edge id=":A_0" function="internal">
        <lane id=":A_0_0" index="0" speed="30.00" length="100.02" width="3.50" shape="800.00,-12.25 900.00,-8.75"/>
        <lane id=":A_0_1" index="1" speed="30.00" length="100.02" width="3.50" shape="800.00,-8.75 900.00,-8.75"/>
        <lane id=":A_0_2" index="2" speed="30.00" length="100.02" width="3.50" shape="800.00,-5.25 900.00,-5.25"/>
        <lane id=":A_0_3" index="3" speed="30.00" length="100.02" width="3.50" shape="800.00,-1.75 900.00,-1.75"/>
    </edge>
    <edge id=":D_0" function="internal">
        <lane id=":D_0_0" index="0" speed="25.00" length="8.96" width="3.50" shape="1546.00,-8.75 1548.48,-9.30 1550.00,-10.50 1551.52,-11.70 1554.00,-12.25"/>
    </edge>
    <edge id=":D_1" function="internal">
        <lane id=":D_1_0" index="0" speed="30.00" length="8.00" width="3.50" shape="1546.00,-8.75 1554.00,-8.75"/>
        <lane id=":D_1_1" index="1" speed="30.00" length="8.00" width="3.50" shape="1546.00,-5.25 1554.00,-5.25"/>
        <lane id=":D_1_2" index="2" speed="30.00" length="8.00" width="3.50" shape="1546.00,-1.75 1554.00,-1.75"/>
    </edge>
    <edge id=":M_0" function="internal">
        <lane id=":M_0_0" index="0" speed="30.00" length="3.00" width="3.50" shape="598.50,-8.75 601.50,-8.75"/>
        <lane id=":M_0_1" index="1" speed="30.00" length="3.00" width="3.50" shape="598.50,-5.25 601.50,-5.25"/>
        <lane id=":M_0_2" index="2" speed="30.00" length="3.00" width="3.50" shape="598.50,-1.75 601.50,-1.75"/>
    </edge>
    <edge id=":M_3" function="internal">
        <lane id=":M_3_0" index="0" speed="25.00" length="3.00" width="3.50" shape="598.50,-12.25 601.50,-12.25"/>
    </edge>

    <edge id="A2D" from="A" to="D" priority="3">
        <lane id="A2D_0" index="0" speed="30.00" length="646.00" width="3.50" shape="900.00,-8.75 1546.00,-8.75"/>
        <lane id="A2D_1" index="1" speed="30.00" length="646.00" width="3.50" shape="900.00,-5.25 1546.00,-5.25"/>
        <lane id="A2D_2" index="2" speed="30.00" length="646.00" width="3.50" shape="900.00,-1.75 1546.00,-1.75"/>
    </edge>
    <edge id="D2E" from="D" to="E" priority="3">
        <lane id="D2E_0" index="0" speed="30.00" length="446.00" width="3.50" shape="1554.00,-8.75 2000.00,-8.75"/>
        <lane id="D2E_1" index="1" speed="30.00" length="446.00" width="3.50" shape="1554.00,-5.25 2000.00,-5.25"/>
        <lane id="D2E_2" index="2" speed="30.00" length="446.00" width="3.50" shape="1554.00,-1.75 2000.00,-1.75"/>
    </edge>
    <edge id="D2X" from="D" to="X" priority="1" shape="1550.00,-10.50 1620.00,-10.50 1700.00,-25.00 1800.00,-60.00">
        <lane id="D2X_0" index="0" speed="20.00" length="252.66" width="3.50" shape="1554.00,-12.25 1619.84,-12.25 1699.55,-26.70 1799.42,-61.65"/>
    </edge>
    <edge id="M2A" from="M" to="A" priority="3">
        <lane id="M2A_0" index="0" speed="30.00" length="198.50" width="3.50" acceleration="1" shape="601.50,-12.25 800.00,-12.25"/>
        <lane id="M2A_1" index="1" speed="30.00" length="198.50" width="3.50" shape="601.50,-8.75 800.00,-8.75"/>
        <lane id="M2A_2" index="2" speed="30.00" length="198.50" width="3.50" shape="601.50,-5.25 800.00,-5.25"/>
        <lane id="M2A_3" index="3" speed="30.00" length="198.50" width="3.50" shape="601.50,-1.75 800.00,-1.75"/>
    </edge>
    <edge id="R2M" from="R" to="M" priority="1" shape="300.00,-60.00 450.00,-25.00 540.00,-10.50 600.00,-10.50">
        <lane id="R2M_0" index="0" speed="20.00" length="303.29" width="3.50" shape="300.40,-61.70 450.34,-26.72 540.14,-12.25 598.50,-12.25"/>
    </edge>
    <edge id="W2M" from="W" to="M" priority="3">
        <lane id="W2M_0" index="0" speed="30.00" length="598.50" width="3.50" shape="0.00,-8.75 598.50,-8.75"/>
        <lane id="W2M_1" index="1" speed="30.00" length="598.50" width="3.50" shape="0.00,-5.25 598.50,-5.25"/>
        <lane id="W2M_2" index="2" speed="30.00" length="598.50" width="3.50" shape="0.00,-1.75 598.50,-1.75"/>
    </edge>

    <junction id="A" type="priority" x="850.00" y="0.00" incLanes="M2A_0 M2A_1 M2A_2 M2A_3" intLanes=":A_0_0 :A_0_1 :A_0_2 :A_0_3" shape="800.00,0.00 800.00,-14.00 900.00,-10.50 900.00,0.00" customShape="1">
        <request index="0" response="0010" foes="0010" cont="0"/>
        <request index="1" response="0000" foes="0001" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="D" type="priority" x="1550.00" y="0.00" incLanes="A2D_0 A2D_1 A2D_2" intLanes=":D_0_0 :D_1_0 :D_1_1 :D_1_2" shape="1554.00,0.00 1554.00,-14.00 1550.96,-13.09 1549.04,-11.41 1547.81,-10.76 1546.00,-10.50 1546.00,0.00">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="E" type="dead_end" x="2000.00" y="0.00" incLanes="D2E_0 D2E_1 D2E_2" intLanes="" shape="2000.00,-10.50 2000.00,0.00"/>
    <junction id="M" type="priority" x="600.00" y="0.00" incLanes="W2M_0 W2M_1 W2M_2 R2M_0" intLanes=":M_0_0 :M_0_1 :M_0_2 :M_3_0" shape="601.50,0.00 601.50,-14.00 598.50,-14.00 598.50,0.00">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="R" type="dead_end" x="300.00" y="-60.00" incLanes="" intLanes="" shape="300.00,-60.00 300.80,-63.41"/>
    <junction id="W" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-10.50"/>
    <junction id="X" type="dead_end" x="1800.00" y="-60.00" incLanes="D2X_0" intLanes="" shape="1798.84,-63.30 1800.00,-60.00"/>

    <connection from="A2D" to="D2X" fromLane="0" toLane="0" via=":D_0_0" dir="s" state="M"/>
    <connection from="A2D" to="D2E" fromLane="0" toLane="0" via=":D_1_0" dir="s" state="M"/>
    <connection from="A2D" to="D2E" fromLane="1" toLane="1" via=":D_1_1" dir="s" state="M"/>
    <connection from="A2D" to="D2E" fromLane="2" toLane="2" via=":D_1_2" dir="s" state="M"/>
    <connection from="M2A" to="A2D" fromLane="0" toLane="0" via=":A_0_0" dir="s" state="m"/>
    <connection from="M2A" to="A2D" fromLane="1" toLane="0" keepClear="0" via=":A_0_1" dir="s" state="M"/>
    <connection from="M2A" to="A2D" fromLane="2" toLane="1" keepClear="0" via=":A_0_2" dir="s" state="M"/>
    <connection from="M2A" to="A2D" fromLane="3" toLane="2" keepClear="0" via=":A_0_3" dir="s" state="M"/>
    <connection from="R2M" to="M2A" fromLane="0" toLane="0" via=":M_3_0" dir="s" state="M"/>
    <connection from="W2M" to="M2A" fromLane="0" toLane="1" via=":M_0_0" dir="s" state="M"/>
    <connection from="W2M" to="M2A" fromLane="1" toLane="2" via=":M_0_1" dir="s" state="M"/>
    <connection from="W2M" to="M2A" fromLane="2" toLane="3" via=":M_0_2" dir="s" state="M"/>

    <connection from=":A_0" to="A2D" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A_0" to="A2D" fromLane="1" toLane="0" dir="s" state="M"/>
    <connection from=":A_0" to="A2D" fromLane="2" toLane="1" dir="s" state="M"/>
    <connection from=":A_0" to="A2D" fromLane="3" toLane="2" dir="s" state="M"/>
    <connection from=":D_0" to="D2X" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D_1" to="D2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D_1" to="D2E" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":D_1" to="D2E" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":M_0" to="M2A" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":M_0" to="M2A" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":M_0" to="M2A" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":M_3" to="M2A" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
