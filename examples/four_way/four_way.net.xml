<?xml version="1.0" encoding="UTF-8"?>



<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-150.00,-150.00,150.00,150.00" origBoundary="-150.00,-150.00,150.00,150.00" projParameter="!"/>

    <edge id=":J_0" function="internal">
        <lane id=":J_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="-1.75,7.50 -2.11,4.98 -3.19,3.19 -4.98,2.11 -7.50,1.75"/>
    </edge>
    <edge id=":J_1" function="internal">
        <lane id=":J_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="-1.75,7.50 -1.75,-7.50">
            <neigh lane=":J_7_0"/>
        </lane>
    </edge>
    <edge id=":J_2" function="internal">
        <lane id=":J_2_0" index="0" speed="8.01" length="14.13" width="3.50" shape="-1.75,7.50 -0.92,4.22 1.24,1.24 4.22,-0.92 7.50,-1.75"/>
    </edge>
    <edge id=":J_3" function="internal">
        <lane id=":J_3_0" index="0" speed="6.62" length="9.27" width="3.50" shape="7.50,1.75 4.98,2.11 3.19,3.19 2.11,4.98 1.75,7.50"/>
    </edge>
    <edge id=":J_4" function="internal">
        <lane id=":J_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="7.50,1.75 -7.50,1.75">
            <neigh lane=":J_10_0"/>
        </lane>
    </edge>
    <edge id=":J_5" function="internal">
        <lane id=":J_5_0" index="0" speed="8.01" length="4.50" width="3.50" shape="7.50,1.75 4.22,0.92 3.31,0.26"/>
    </edge>
    <edge id=":J_12" function="internal">
        <lane id=":J_12_0" index="0" speed="8.01" length="9.63" width="3.50" shape="3.31,0.26 1.24,-1.24 -0.92,-4.22 -1.75,-7.50"/>
    </edge>
    <edge id=":J_6" function="internal">
        <lane id=":J_6_0" index="0" speed="6.62" length="9.27" width="3.50" shape="1.75,-7.50 2.11,-4.98 3.19,-3.19 4.98,-2.11 7.50,-1.75"/>
    </edge>
    <edge id=":J_7" function="internal">
        <lane id=":J_7_0" index="0" speed="13.89" length="15.00" width="3.50" shape="1.75,-7.50 1.75,7.50">
            <neigh lane=":J_1_0"/>
        </lane>
    </edge>
    <edge id=":J_8" function="internal">
        <lane id=":J_8_0" index="0" speed="8.01" length="14.13" width="3.50" shape="1.75,-7.50 0.92,-4.22 -1.24,-1.24 -4.22,0.92 -7.50,1.75"/>
    </edge>
    <edge id=":J_9" function="internal">
        <lane id=":J_9_0" index="0" speed="6.62" length="9.27" width="3.50" shape="-7.50,-1.75 -4.98,-2.11 -3.19,-3.19 -2.11,-4.98 -1.75,-7.50"/>
    </edge>
    <edge id=":J_10" function="internal">
        <lane id=":J_10_0" index="0" speed="13.89" length="15.00" width="3.50" shape="-7.50,-1.75 7.50,-1.75">
            <neigh lane=":J_4_0"/>
        </lane>
    </edge>
    <edge id=":J_11" function="internal">
        <lane id=":J_11_0" index="0" speed="8.01" length="4.50" width="3.50" shape="-7.50,-1.75 -4.22,-0.92 -3.31,-0.26"/>
    </edge>
    <edge id=":J_13" function="internal">
        <lane id=":J_13_0" index="0" speed="8.01" length="9.63" width="3.50" shape="-3.31,-0.26 -1.24,1.24 0.92,4.22 1.75,7.50"/>
    </edge>

    <edge id="E2J" from="E" to="J" priority="2">
        <lane id="E2J_0" index="0" speed="13.89" length="142.50" width="3.50" shape="150.00,1.75 7.50,1.75">
            <neigh lane="J2E_0"/>
        </lane>
    </edge>
    <edge id="J2E" from="J" to="E" priority="2">
        <lane id="J2E_0" index="0" speed="13.89" length="142.50" width="3.50" shape="7.50,-1.75 150.00,-1.75">
            <neigh lane="E2J_0"/>
        </lane>
    </edge>
    <edge id="J2N" from="J" to="N" priority="1">
        <lane id="J2N_0" index="0" speed="13.89" length="142.50" width="3.50" shape="1.75,7.50 1.75,150.00">
            <neigh lane="N2J_0"/>
        </lane>
    </edge>
    <edge id="J2S" from="J" to="S" priority="1">
        <lane id="J2S_0" index="0" speed="13.89" length="142.50" width="3.50" shape="-1.75,-7.50 -1.75,-150.00">
            <neigh lane="S2J_0"/>
        </lane>
    </edge>
    <edge id="J2W" from="J" to="W" priority="2">
        <lane id="J2W_0" index="0" speed="13.89" length="142.50" width="3.50" shape="-7.50,1.75 -150.00,1.75">
            <neigh lane="W2J_0"/>
        </lane>
    </edge>
    <edge id="N2J" from="N" to="J" priority="1">
        <lane id="N2J_0" index="0" speed="13.89" length="142.50" width="3.50" shape="-1.75,150.00 -1.75,7.50">
            <neigh lane="J2N_0"/>
        </lane>
    </edge>
    <edge id="S2J" from="S" to="J" priority="1">
        <lane id="S2J_0" index="0" speed="13.89" length="142.50" width="3.50" shape="1.75,-150.00 1.75,-7.50">
            <neigh lane="J2S_0"/>
        </lane>
    </edge>
    <edge id="W2J" from="W" to="J" priority="2">
        <lane id="W2J_0" index="0" speed="13.89" length="142.50" width="3.50" shape="-150.00,-1.75 -7.50,-1.75">
            <neigh lane="J2W_0"/>
        </lane>
    </edge>

    <junction id="E" type="dead_end" x="150.00" y="0.00" incLanes="J2E_0" intLanes="" shape="150.00,0.00 150.00,-3.50 150.00,0.00"/>
    <junction id="J" type="priority" x="0.00" y="0.00" incLanes="N2J_0 E2J_0 S2J_0 W2J_0" intLanes=":J_0_0 :J_1_0 :J_2_0 :J_3_0 :J_4_0 :J_12_0 :J_6_0 :J_7_0 :J_8_0 :J_9_0 :J_10_0 :J_13_0" shape="-3.50,7.50 3.50,7.50 3.94,5.28 4.50,4.50 5.28,3.94 6.28,3.61 7.50,3.50 7.50,-3.50 5.28,-3.94 4.50,-4.50 3.94,-5.28 3.61,-6.28 3.50,-7.50 -3.50,-7.50 -3.94,-5.28 -4.50,-4.50 -5.28,-3.94 -6.28,-3.61 -7.50,-3.50 -7.50,3.50 -5.28,3.94 -4.50,4.50 -3.94,5.28 -3.61,6.28">
        <request index="0"  response="000000010000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000110000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011110000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000000" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000000" foes="011110000110" cont="1"/>
        <request index="6"  response="010000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="110000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="110000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000000000000" foes="000111100110" cont="0"/>
        <request index="11" response="000000011000" foes="000110011110" cont="1"/>
    </junction>
    <junction id="N" type="dead_end" x="0.00" y="150.00" incLanes="J2N_0" intLanes="" shape="0.00,150.00 3.50,150.00 0.00,150.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-150.00" incLanes="J2S_0" intLanes="" shape="0.00,-150.00 -3.50,-150.00 0.00,-150.00"/>
    <junction id="W" type="dead_end" x="-150.00" y="0.00" incLanes="J2W_0" intLanes="" shape="-150.00,0.00 -150.00,3.50 -150.00,0.00"/>

    <junction id=":J_12_0" type="internal" x="3.31" y="0.26" incLanes=":J_5_0 W2J_0" intLanes=":J_1_0 :J_2_0 :J_7_0 :J_8_0 :J_9_0 :J_10_0"/>
    <junction id=":J_13_0" type="internal" x="-3.31" y="-0.26" incLanes=":J_11_0 E2J_0" intLanes=":J_1_0 :J_2_0 :J_3_0 :J_4_0 :J_7_0 :J_8_0"/>

    <connection from="E2J" to="J2N" fromLane="0" toLane="0" via=":J_3_0" dir="r" state="M"/>
    <connection from="E2J" to="J2W" fromLane="0" toLane="0" via=":J_4_0" dir="s" state="M"/>
    <connection from="E2J" to="J2S" fromLane="0" toLane="0" via=":J_5_0" dir="l" state="m"/>
    <connection from="N2J" to="J2W" fromLane="0" toLane="0" via=":J_0_0" dir="r" state="m"/>
    <connection from="N2J" to="J2S" fromLane="0" toLane="0" via=":J_1_0" dir="s" state="m"/>
    <connection from="N2J" to="J2E" fromLane="0" toLane="0" via=":J_2_0" dir="l" state="m"/>
    <connection from="S2J" to="J2E" fromLane="0" toLane="0" via=":J_6_0" dir="r" state="m"/>
    <connection from="S2J" to="J2N" fromLane="0" toLane="0" via=":J_7_0" dir="s" state="m"/>
    <connection from="S2J" to="J2W" fromLane="0" toLane="0" via=":J_8_0" dir="l" state="m"/>
    <connection from="W2J" to="J2S" fromLane="0" toLane="0" via=":J_9_0" dir="r" state="M"/>
    <connection from="W2J" to="J2E" fromLane="0" toLane="0" via=":J_10_0" dir="s" state="M"/>
    <connection from="W2J" to="J2N" fromLane="0" toLane="0" via=":J_11_0" dir="l" state="m"/>

    <connection from=":J_0" to="J2W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_1" to="J2S" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_2" to="J2E" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J_3" to="J2N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_4" to="J2W" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_5" to="J2S" fromLane="0" toLane="0" via=":J_12_0" dir="l" state="m"/>
    <connection from=":J_12" to="J2S" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J_6" to="J2E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_7" to="J2N" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_8" to="J2W" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":J_9" to="J2S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":J_10" to="J2E" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":J_11" to="J2N" fromLane="0" toLane="0" via=":J_13_0" dir="l" state="m"/>
    <connection from=":J_13" to="J2N" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
