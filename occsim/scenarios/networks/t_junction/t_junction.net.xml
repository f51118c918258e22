<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T10:35:52.438037+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_nets/t_junction/t_junction.nod.xml"/>
        <edge-files value="/work/main/sumo_nets/t_junction/t_junction.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_nets/t_junction/t_junction.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-200.00,-100.00,200.00,0.00" origBoundary="-200.00,-100.00,200.00,0.00" projParameter="!"/>

    <edge id=":J_0" function="internal">
        <lane id=":J_0_0" index="0" speed="15.00" length="15.00" width="3.50" shape="7.50,1.75 -7.50,1.75">
            <neigh lane=":J_5_0"/>
        </lane>
    </edge>
    <edge id=":J_1" function="internal">
        <lane id=":J_1_0" index="0" speed="8.22" length="4.50" width="3.50" shape="7.50,1.75 3.45,1.17 3.10,0.96"/>
    </edge>
    <edge id=":J_6" function="internal">
        <lane id=":J_6_0" index="0" speed="8.22" length="10.42" width="3.50" shape="3.10,0.96 0.56,-0.56 -1.17,-3.45 -1.75,-7.50"/>
    </edge>
    <edge id=":J_2" function="internal">
        <lane id=":J_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="1.75,-7.50 2.11,-4.98 3.19,-3.19 4.98,-2.11 7.50,-1.75"/>
    </edge>
    <edge id=":J_3" function="internal">
        <lane id=":J_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="1.75,-7.50 1.17,-3.45 -0.56,-0.56 -3.45,1.17 -7.50,1.75"/>
    </edge>
    <edge id=":J_4" function="internal">
        <lane id=":J_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="-7.50,-1.75 -4.98,-2.11 -3.19,-3.19 -2.11,-4.98 -1.75,-7.50"/>
    </edge>
    <edge id=":J_5" function="internal">
        <lane id=":J_5_0" index="0" speed="15.00" length="15.00" width="3.50" shape="-7.50,-1.75 7.50,-1.75">
            <neigh lane=":J_0_0"/>
        </lane>
    </edge>

    <edge id="E2J" from="E" to="J" priority="2">
        <lane id="E2J_0" index="0" speed="15.00" length="192.50" width="3.50" shape="200.00,1.75 7.50,1.75">
            <neigh lane="J2E_0"/>
        </lane>
    </edge>
    <edge id="J2E" from="J" to="E" priority="2">
        <lane id="J2E_0" index="0" speed="15.00" length="192.50" width="3.50" shape="7.50,-1.75 200.00,-1.75">
            <neigh lane="E2J_0"/>
        </lane>
    </edge>
    <edge id="J2S" from="J" to="S" priority="1">
        <lane id="J2S_0" index="0" speed="15.00" length="92.50" width="3.50" shape="-1.75,-7.50 -1.75,-100.00">
            <neigh lane="S2J_0"/>
        </lane>
    </edge>
    <edge id="J2W" from="J" to="W" priority="2">
        <lane id="J2W_0" index="0" speed="15.00" length="192.50" width="3.50" shape="-7.50,1.75 -200.00,1.75">
            <neigh lane="W2J_0"/>
        </lane>
    </edge>
    <edge id="S2J" from="S" to="J" priority="1">
        <lane id="S2J_0" index="0" speed="15.00" length="92.50" width="3.50" shape="1.75,-100.00 1.75,-7.50">
            <neigh lane="J2S_0"/>
        </lane>
    </edge>
    <edge id="W2J" from="W" to="J" priority="2">
        <lane id="W2J_0" index="0" speed="15.00" length="192.50" width="3.50" shape="-200.00,-1.75 -7.50,-1.75">
            <neigh lane="J2W_0"/>
        </lane>
    </edge>

    <junction id="E" type="dead_end" x="200.00" y="0.00" incLanes="J2E_0" intLanes="" shape="200.00,0.00 200.00,-3.50 200.00,0.00"/>
    <junction id="J" type="priority" x="0.00" y="0.00" incLanes="E2J_0 S2J_0 W2J_0" intLanes=":J_0_0 :J_6_0 :J_2_0 :J_3_0 :J_4_0 :J_5_0" shape="7.50,3.50 7.50,-3.50 5.28,-3.94 4.50,-4.50 3.94,-5.28 3.61,-6.28 3.50,-7.50 -3.50,-7.50 -3.94,-5.28 -4.50,-4.50 -5.28,-3.94 -6.28,-3.61 -7.50,-3.50 -7.50,3.50">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="1"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="S" type="dead_end" x="0.00" y="-100.00" incLanes="J2S_0" intLanes="" shape="0.00,-100.00 -3.50,-100.00 0.00,-100.00"/>
    <junction id="W" type="dead_end" x="-200.00" y="0.00" incLanes="J2W_0" intLanes="" shape="-200.00,0.00 -200.00,3.50 -200.00,0.00"/>

    <junction id=":J_6_0" type="internal" x="3.10" y="0.96" incLanes=":J_1_0 W2J_0" intLanes=":J_3_0 :J_4_0 :J_5_0"/>

    <connection from="E2J" to="J2W" fromLane="0" toLane="0" via=":J_0_0" dir="s" state="M"/>
    <connection from="E2J" to="J2S" fromLane="0" toLane="0" via=":J_1_0" dir="l" state="m"/>
    <connection from="S2J" to="J2E" fromLane="0" toLane="0" via=":J_2_0" dir="r" state="m"/>
    <connection from="S2J" to="J2W" fromLane="0" toLane="0" via=":J_3_0" dir="l" state="m"/>
    <connection from="W2J" to="J2S" fromLane="0" toLane="0" via=":J_4_0" dir="r" state="M"/>
    <connection from="W2J" to="J2E" fromLane="0" toLane="0" via=":J_5_0" dir="s" state="M"/>

    <connection from=":J_0" to="J2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_1" to="J2S" fromLane="0" toLane="0" via=":J_6_0" dir="l" state="m"/>
    <connection from=":J_6" to="J2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J_2" to="J2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_3" to="J2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J_4" to="J2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_5" to="J2E" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
