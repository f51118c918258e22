<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T10:35:52.144967+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_nets/blind_summit/blind_summit.nod.xml"/>
        <edge-files value="/work/main/sumo_nets/blind_summit/blind_summit.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_nets/blind_summit/blind_summit.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,658.32,0.00" origBoundary="0.00,0.00,658.32,0.00" projParameter="!"/>

    <edge id="-E0" from="E" to="W" priority="-1" shape="658.32,0.00 408.32,0.00 329.16,0.00,10.00 250.00,0.00 0.00,0.00">
        <lane id="-E0_0" index="0" speed="30.00" length="659.58" width="3.50" shape="658.32,1.75 408.32,1.75 329.16,1.75,10.00 250.00,1.75 0.00,1.75">
            <neigh lane="E0_0"/>
        </lane>
    </edge>
    <edge id="E0" from="W" to="E" priority="-1" shape="0.00,0.00 250.00,0.00 329.16,0.00,10.00 408.32,0.00 658.32,0.00">
        <lane id="E0_0" index="0" speed="30.00" length="659.58" width="3.50" shape="0.00,-1.75 250.00,-1.75 329.16,-1.75,10.00 408.32,-1.75 658.32,-1.75">
            <neigh lane="-E0_0"/>
        </lane>
    </edge>

    <junction id="E" type="dead_end" x="658.32" y="0.00" incLanes="E0_0" intLanes="" shape="658.32,0.00 658.32,-3.50 658.32,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="0.00" incLanes="-E0_0" intLanes="" shape="0.00,0.00 0.00,3.50 0.00,0.00"/>

</net>
