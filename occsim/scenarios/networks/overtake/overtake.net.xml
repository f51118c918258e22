<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13T10:35:52.289265+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="/work/main/sumo_nets/overtake/overtake.nod.xml"/>
        <edge-files value="/work/main/sumo_nets/overtake/overtake.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_nets/overtake/overtake.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,2000.00,0.00" origBoundary="0.00,0.00,2000.00,0.00" projParameter="!"/>

    <edge id="-E0" from="E" to="W" priority="-1">
        <lane id="-E0_0" index="0" speed="20.00" length="2000.00" width="3.50" shape="2000.00,1.75 0.00,1.75">
            <neigh lane="E0_0"/>
        </lane>
    </edge>
    <edge id="E0" from="W" to="E" priority="-1">
        <lane id="E0_0" index="0" speed="20.00" length="2000.00" width="3.50" shape="0.00,-1.75 2000.00,-1.75">
            <neigh lane="-E0_0"/>
        </lane>
    </edge>

    <junction id="E" type="dead_end" x="2000.00" y="0.00" incLanes="E0_0" intLanes="" shape="2000.00,0.00 2000.00,-3.50 2000.00,0.00"/>
    <junction id="W" type="dead_end" x="0.00" y="0.00" incLanes="-E0_0" intLanes="" shape="0.00,0.00 0.00,3.50 0.00,0.00"/>

</net>
