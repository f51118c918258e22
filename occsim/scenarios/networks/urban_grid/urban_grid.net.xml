<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-17T18:25:52.015290+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="../../../../sumo_nets/urban_grid/urban_grid.nod.xml"/>
        <edge-files value="../../../../sumo_nets/urban_grid/urban_grid.edg.xml"/>
    </input>

    <output>
        <output-file value="urban_grid.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,300.00,300.00" origBoundary="0.00,0.00,300.00,300.00" projParameter="!"/>

    <edge id=":A0_0" function="internal">
        <lane id=":A0_0_0" index="0" speed="6.36" length="8.47" width="3.50" shape="-1.75,3.50 -1.42,1.20 -0.44,-0.44 1.20,-1.42 3.50,-1.75"/>
    </edge>
    <edge id=":A0_1" function="internal">
        <lane id=":A0_1_0" index="0" speed="4.08" length="2.82" width="3.50" shape="3.50,1.75 2.73,1.86 2.19,2.19 1.86,2.73 1.75,3.50"/>
    </edge>
    <edge id=":A1_0" function="internal">
        <lane id=":A1_0_0" index="0" speed="13.89" length="15.00" width="3.50" shape="-1.75,107.50 -1.75,92.50">
            <neigh lane=":A1_5_0"/>
        </lane>
    </edge>
    <edge id=":A1_1" function="internal">
        <lane id=":A1_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="-1.75,107.50 -1.17,103.45 0.56,100.56 3.45,98.83 7.50,98.25"/>
    </edge>
    <edge id=":A1_2" function="internal">
        <lane id=":A1_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="7.50,101.75 4.98,102.11 3.19,103.19 2.11,104.98 1.75,107.50"/>
    </edge>
    <edge id=":A1_3" function="internal">
        <lane id=":A1_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="7.50,101.75 3.45,101.17 0.56,99.44 -1.17,96.55 -1.75,92.50"/>
    </edge>
    <edge id=":A1_4" function="internal">
        <lane id=":A1_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="1.75,92.50 2.11,95.02 3.19,96.81 4.98,97.89 7.50,98.25"/>
    </edge>
    <edge id=":A1_5" function="internal">
        <lane id=":A1_5_0" index="0" speed="13.89" length="15.00" width="3.50" shape="1.75,92.50 1.75,107.50">
            <neigh lane=":A1_0_0"/>
        </lane>
    </edge>
    <edge id=":A2_0" function="internal">
        <lane id=":A2_0_0" index="0" speed="13.89" length="15.00" width="3.50" shape="-1.75,207.50 -1.75,192.50">
            <neigh lane=":A2_5_0"/>
        </lane>
    </edge>
    <edge id=":A2_1" function="internal">
        <lane id=":A2_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="-1.75,207.50 -1.17,203.45 0.56,200.56 3.45,198.83 7.50,198.25"/>
    </edge>
    <edge id=":A2_2" function="internal">
        <lane id=":A2_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="7.50,201.75 4.98,202.11 3.19,203.19 2.11,204.98 1.75,207.50"/>
    </edge>
    <edge id=":A2_3" function="internal">
        <lane id=":A2_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="7.50,201.75 3.45,201.17 0.56,199.44 -1.17,196.55 -1.75,192.50"/>
    </edge>
    <edge id=":A2_4" function="internal">
        <lane id=":A2_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="1.75,192.50 2.11,195.02 3.19,196.81 4.98,197.89 7.50,198.25"/>
    </edge>
    <edge id=":A2_5" function="internal">
        <lane id=":A2_5_0" index="0" speed="13.89" length="15.00" width="3.50" shape="1.75,192.50 1.75,207.50">
            <neigh lane=":A2_0_0"/>
        </lane>
    </edge>
    <edge id=":A3_0" function="internal">
        <lane id=":A3_0_0" index="0" speed="6.36" length="8.47" width="3.50" shape="3.50,301.75 1.20,301.42 -0.44,300.44 -1.42,298.80 -1.75,296.50"/>
    </edge>
    <edge id=":A3_1" function="internal">
        <lane id=":A3_1_0" index="0" speed="4.08" length="2.82" width="3.50" shape="1.75,296.50 1.86,297.27 2.19,297.81 2.73,298.14 3.50,298.25"/>
    </edge>
    <edge id=":B0_0" function="internal">
        <lane id=":B0_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="98.25,7.50 97.89,4.98 96.81,3.19 95.02,2.11 92.50,1.75"/>
    </edge>
    <edge id=":B0_1" function="internal">
        <lane id=":B0_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="98.25,7.50 98.83,3.45 100.56,0.56 103.45,-1.17 107.50,-1.75"/>
    </edge>
    <edge id=":B0_2" function="internal">
        <lane id=":B0_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="107.50,1.75 104.98,2.11 103.19,3.19 102.11,4.98 101.75,7.50"/>
    </edge>
    <edge id=":B0_3" function="internal">
        <lane id=":B0_3_0" index="0" speed="13.89" length="15.00" width="3.50" shape="107.50,1.75 92.50,1.75">
            <neigh lane=":B0_4_0"/>
        </lane>
    </edge>
    <edge id=":B0_4" function="internal">
        <lane id=":B0_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="92.50,-1.75 107.50,-1.75">
            <neigh lane=":B0_3_0"/>
        </lane>
    </edge>
    <edge id=":B0_5" function="internal">
        <lane id=":B0_5_0" index="0" speed="8.22" length="4.50" width="3.50" shape="92.50,-1.75 96.55,-1.17 96.90,-0.96"/>
    </edge>
    <edge id=":B0_6" function="internal">
        <lane id=":B0_6_0" index="0" speed="8.22" length="10.42" width="3.50" shape="96.90,-0.96 99.44,0.56 101.17,3.45 101.75,7.50"/>
    </edge>
    <edge id=":B1_0" function="internal">
        <lane id=":B1_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="98.25,107.50 97.89,104.98 96.81,103.19 95.02,102.11 92.50,101.75"/>
    </edge>
    <edge id=":B1_1" function="internal">
        <lane id=":B1_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="98.25,107.50 98.25,92.50">
            <neigh lane=":B1_7_0"/>
        </lane>
    </edge>
    <edge id=":B1_2" function="internal">
        <lane id=":B1_2_0" index="0" speed="8.01" length="14.13" width="3.50" shape="98.25,107.50 99.08,104.22 101.24,101.24 104.22,99.08 107.50,98.25"/>
    </edge>
    <edge id=":B1_3" function="internal">
        <lane id=":B1_3_0" index="0" speed="6.62" length="9.27" width="3.50" shape="107.50,101.75 104.98,102.11 103.19,103.19 102.11,104.98 101.75,107.50"/>
    </edge>
    <edge id=":B1_4" function="internal">
        <lane id=":B1_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="107.50,101.75 92.50,101.75">
            <neigh lane=":B1_10_0"/>
        </lane>
    </edge>
    <edge id=":B1_5" function="internal">
        <lane id=":B1_5_0" index="0" speed="8.01" length="4.50" width="3.50" shape="107.50,101.75 104.22,100.92 103.31,100.26"/>
    </edge>
    <edge id=":B1_12" function="internal">
        <lane id=":B1_12_0" index="0" speed="8.01" length="9.63" width="3.50" shape="103.31,100.26 101.24,98.76 99.08,95.78 98.25,92.50"/>
    </edge>
    <edge id=":B1_6" function="internal">
        <lane id=":B1_6_0" index="0" speed="6.62" length="9.27" width="3.50" shape="101.75,92.50 102.11,95.02 103.19,96.81 104.98,97.89 107.50,98.25"/>
    </edge>
    <edge id=":B1_7" function="internal">
        <lane id=":B1_7_0" index="0" speed="13.89" length="15.00" width="3.50" shape="101.75,92.50 101.75,107.50">
            <neigh lane=":B1_1_0"/>
        </lane>
    </edge>
    <edge id=":B1_8" function="internal">
        <lane id=":B1_8_0" index="0" speed="8.01" length="14.13" width="3.50" shape="101.75,92.50 100.92,95.78 98.76,98.76 95.78,100.92 92.50,101.75"/>
    </edge>
    <edge id=":B1_9" function="internal">
        <lane id=":B1_9_0" index="0" speed="6.62" length="9.27" width="3.50" shape="92.50,98.25 95.02,97.89 96.81,96.81 97.89,95.02 98.25,92.50"/>
    </edge>
    <edge id=":B1_10" function="internal">
        <lane id=":B1_10_0" index="0" speed="13.89" length="15.00" width="3.50" shape="92.50,98.25 107.50,98.25">
            <neigh lane=":B1_4_0"/>
        </lane>
    </edge>
    <edge id=":B1_11" function="internal">
        <lane id=":B1_11_0" index="0" speed="8.01" length="4.50" width="3.50" shape="92.50,98.25 95.78,99.08 96.69,99.74"/>
    </edge>
    <edge id=":B1_13" function="internal">
        <lane id=":B1_13_0" index="0" speed="8.01" length="9.63" width="3.50" shape="96.69,99.74 98.76,101.24 100.92,104.22 101.75,107.50"/>
    </edge>
    <edge id=":B2_0" function="internal">
        <lane id=":B2_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="98.25,207.50 97.89,204.98 96.81,203.19 95.02,202.11 92.50,201.75"/>
    </edge>
    <edge id=":B2_1" function="internal">
        <lane id=":B2_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="98.25,207.50 98.25,192.50">
            <neigh lane=":B2_7_0"/>
        </lane>
    </edge>
    <edge id=":B2_2" function="internal">
        <lane id=":B2_2_0" index="0" speed="8.01" length="14.13" width="3.50" shape="98.25,207.50 99.08,204.22 101.24,201.24 104.22,199.08 107.50,198.25"/>
    </edge>
    <edge id=":B2_3" function="internal">
        <lane id=":B2_3_0" index="0" speed="6.62" length="9.27" width="3.50" shape="107.50,201.75 104.98,202.11 103.19,203.19 102.11,204.98 101.75,207.50"/>
    </edge>
    <edge id=":B2_4" function="internal">
        <lane id=":B2_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="107.50,201.75 92.50,201.75">
            <neigh lane=":B2_10_0"/>
        </lane>
    </edge>
    <edge id=":B2_5" function="internal">
        <lane id=":B2_5_0" index="0" speed="8.01" length="14.13" width="3.50" shape="107.50,201.75 104.22,200.92 101.24,198.76 99.08,195.78 98.25,192.50"/>
    </edge>
    <edge id=":B2_6" function="internal">
        <lane id=":B2_6_0" index="0" speed="6.62" length="9.27" width="3.50" shape="101.75,192.50 102.11,195.02 103.19,196.81 104.98,197.89 107.50,198.25"/>
    </edge>
    <edge id=":B2_7" function="internal">
        <lane id=":B2_7_0" index="0" speed="13.89" length="15.00" width="3.50" shape="101.75,192.50 101.75,207.50">
            <neigh lane=":B2_1_0"/>
        </lane>
    </edge>
    <edge id=":B2_8" function="internal">
        <lane id=":B2_8_0" index="0" speed="8.01" length="14.13" width="3.50" shape="101.75,192.50 100.92,195.78 98.76,198.76 95.78,200.92 92.50,201.75"/>
    </edge>
    <edge id=":B2_9" function="internal">
        <lane id=":B2_9_0" index="0" speed="6.62" length="9.27" width="3.50" shape="92.50,198.25 95.02,197.89 96.81,196.81 97.89,195.02 98.25,192.50"/>
    </edge>
    <edge id=":B2_10" function="internal">
        <lane id=":B2_10_0" index="0" speed="13.89" length="15.00" width="3.50" shape="92.50,198.25 107.50,198.25">
            <neigh lane=":B2_4_0"/>
        </lane>
    </edge>
    <edge id=":B2_11" function="internal">
        <lane id=":B2_11_0" index="0" speed="8.01" length="14.13" width="3.50" shape="92.50,198.25 95.78,199.08 98.76,201.24 100.92,204.22 101.75,207.50"/>
    </edge>
    <edge id=":B3_0" function="internal">
        <lane id=":B3_0_0" index="0" speed="13.89" length="15.00" width="3.50" shape="107.50,301.75 92.50,301.75">
            <neigh lane=":B3_5_0"/>
        </lane>
    </edge>
    <edge id=":B3_1" function="internal">
        <lane id=":B3_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="107.50,301.75 103.45,301.17 100.56,299.44 98.83,296.55 98.25,292.50"/>
    </edge>
    <edge id=":B3_2" function="internal">
        <lane id=":B3_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="101.75,292.50 102.11,295.02 103.19,296.81 104.98,297.89 107.50,298.25"/>
    </edge>
    <edge id=":B3_3" function="internal">
        <lane id=":B3_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="101.75,292.50 101.17,296.55 99.44,299.44 96.55,301.17 92.50,301.75"/>
    </edge>
    <edge id=":B3_4" function="internal">
        <lane id=":B3_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="92.50,298.25 95.02,297.89 96.81,296.81 97.89,295.02 98.25,292.50"/>
    </edge>
    <edge id=":B3_5" function="internal">
        <lane id=":B3_5_0" index="0" speed="13.89" length="15.00" width="3.50" shape="92.50,298.25 107.50,298.25">
            <neigh lane=":B3_0_0"/>
        </lane>
    </edge>
    <edge id=":C0_0" function="internal">
        <lane id=":C0_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="198.25,7.50 197.89,4.98 196.81,3.19 195.02,2.11 192.50,1.75"/>
    </edge>
    <edge id=":C0_1" function="internal">
        <lane id=":C0_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="198.25,7.50 198.83,3.45 200.56,0.56 203.45,-1.17 207.50,-1.75"/>
    </edge>
    <edge id=":C0_2" function="internal">
        <lane id=":C0_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="207.50,1.75 204.98,2.11 203.19,3.19 202.11,4.98 201.75,7.50"/>
    </edge>
    <edge id=":C0_3" function="internal">
        <lane id=":C0_3_0" index="0" speed="13.89" length="15.00" width="3.50" shape="207.50,1.75 192.50,1.75">
            <neigh lane=":C0_4_0"/>
        </lane>
    </edge>
    <edge id=":C0_4" function="internal">
        <lane id=":C0_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="192.50,-1.75 207.50,-1.75">
            <neigh lane=":C0_3_0"/>
        </lane>
    </edge>
    <edge id=":C0_5" function="internal">
        <lane id=":C0_5_0" index="0" speed="8.22" length="4.50" width="3.50" shape="192.50,-1.75 196.55,-1.17 196.90,-0.96"/>
    </edge>
    <edge id=":C0_6" function="internal">
        <lane id=":C0_6_0" index="0" speed="8.22" length="10.42" width="3.50" shape="196.90,-0.96 199.44,0.56 201.17,3.45 201.75,7.50"/>
    </edge>
    <edge id=":C1_0" function="internal">
        <lane id=":C1_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="198.25,107.50 197.89,104.98 196.81,103.19 195.02,102.11 192.50,101.75"/>
    </edge>
    <edge id=":C1_1" function="internal">
        <lane id=":C1_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="198.25,107.50 198.25,92.50">
            <neigh lane=":C1_7_0"/>
        </lane>
    </edge>
    <edge id=":C1_2" function="internal">
        <lane id=":C1_2_0" index="0" speed="8.01" length="14.13" width="3.50" shape="198.25,107.50 199.08,104.22 201.24,101.24 204.22,99.08 207.50,98.25"/>
    </edge>
    <edge id=":C1_3" function="internal">
        <lane id=":C1_3_0" index="0" speed="6.62" length="9.27" width="3.50" shape="207.50,101.75 204.98,102.11 203.19,103.19 202.11,104.98 201.75,107.50"/>
    </edge>
    <edge id=":C1_4" function="internal">
        <lane id=":C1_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="207.50,101.75 192.50,101.75">
            <neigh lane=":C1_10_0"/>
        </lane>
    </edge>
    <edge id=":C1_5" function="internal">
        <lane id=":C1_5_0" index="0" speed="8.01" length="4.50" width="3.50" shape="207.50,101.75 204.22,100.92 203.31,100.26"/>
    </edge>
    <edge id=":C1_12" function="internal">
        <lane id=":C1_12_0" index="0" speed="8.01" length="9.63" width="3.50" shape="203.31,100.26 201.24,98.76 199.08,95.78 198.25,92.50"/>
    </edge>
    <edge id=":C1_6" function="internal">
        <lane id=":C1_6_0" index="0" speed="6.62" length="9.27" width="3.50" shape="201.75,92.50 202.11,95.02 203.19,96.81 204.98,97.89 207.50,98.25"/>
    </edge>
    <edge id=":C1_7" function="internal">
        <lane id=":C1_7_0" index="0" speed="13.89" length="15.00" width="3.50" shape="201.75,92.50 201.75,107.50">
            <neigh lane=":C1_1_0"/>
        </lane>
    </edge>
    <edge id=":C1_8" function="internal">
        <lane id=":C1_8_0" index="0" speed="8.01" length="14.13" width="3.50" shape="201.75,92.50 200.92,95.78 198.76,98.76 195.78,100.92 192.50,101.75"/>
    </edge>
    <edge id=":C1_9" function="internal">
        <lane id=":C1_9_0" index="0" speed="6.62" length="9.27" width="3.50" shape="192.50,98.25 195.02,97.89 196.81,96.81 197.89,95.02 198.25,92.50"/>
    </edge>
    <edge id=":C1_10" function="internal">
        <lane id=":C1_10_0" index="0" speed="13.89" length="15.00" width="3.50" shape="192.50,98.25 207.50,98.25">
            <neigh lane=":C1_4_0"/>
        </lane>
    </edge>
    <edge id=":C1_11" function="internal">
        <lane id=":C1_11_0" index="0" speed="8.01" length="4.50" width="3.50" shape="192.50,98.25 195.78,99.08 196.69,99.74"/>
    </edge>
    <edge id=":C1_13" function="internal">
        <lane id=":C1_13_0" index="0" speed="8.01" length="9.63" width="3.50" shape="196.69,99.74 198.76,101.24 200.92,104.22 201.75,107.50"/>
    </edge>
    <edge id=":C2_0" function="internal">
        <lane id=":C2_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="198.25,207.50 197.89,204.98 196.81,203.19 195.02,202.11 192.50,201.75"/>
    </edge>
    <edge id=":C2_1" function="internal">
        <lane id=":C2_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="198.25,207.50 198.25,192.50">
            <neigh lane=":C2_7_0"/>
        </lane>
    </edge>
    <edge id=":C2_2" function="internal">
        <lane id=":C2_2_0" index="0" speed="8.01" length="14.13" width="3.50" shape="198.25,207.50 199.08,204.22 201.24,201.24 204.22,199.08 207.50,198.25"/>
    </edge>
    <edge id=":C2_3" function="internal">
        <lane id=":C2_3_0" index="0" speed="6.62" length="9.27" width="3.50" shape="207.50,201.75 204.98,202.11 203.19,203.19 202.11,204.98 201.75,207.50"/>
    </edge>
    <edge id=":C2_4" function="internal">
        <lane id=":C2_4_0" index="0" speed="13.89" length="15.00" width="3.50" shape="207.50,201.75 192.50,201.75">
            <neigh lane=":C2_10_0"/>
        </lane>
    </edge>
    <edge id=":C2_5" function="internal">
        <lane id=":C2_5_0" index="0" speed="8.01" length="14.13" width="3.50" shape="207.50,201.75 204.22,200.92 201.24,198.76 199.08,195.78 198.25,192.50"/>
    </edge>
    <edge id=":C2_6" function="internal">
        <lane id=":C2_6_0" index="0" speed="6.62" length="9.27" width="3.50" shape="201.75,192.50 202.11,195.02 203.19,196.81 204.98,197.89 207.50,198.25"/>
    </edge>
    <edge id=":C2_7" function="internal">
        <lane id=":C2_7_0" index="0" speed="13.89" length="15.00" width="3.50" shape="201.75,192.50 201.75,207.50">
            <neigh lane=":C2_1_0"/>
        </lane>
    </edge>
    <edge id=":C2_8" function="internal">
        <lane id=":C2_8_0" index="0" speed="8.01" length="14.13" width="3.50" shape="201.75,192.50 200.92,195.78 198.76,198.76 195.78,200.92 192.50,201.75"/>
    </edge>
    <edge id=":C2_9" function="internal">
        <lane id=":C2_9_0" index="0" speed="6.62" length="9.27" width="3.50" shape="192.50,198.25 195.02,197.89 196.81,196.81 197.89,195.02 198.25,192.50"/>
    </edge>
    <edge id=":C2_10" function="internal">
        <lane id=":C2_10_0" index="0" speed="13.89" length="15.00" width="3.50" shape="192.50,198.25 207.50,198.25">
            <neigh lane=":C2_4_0"/>
        </lane>
    </edge>
    <edge id=":C2_11" function="internal">
        <lane id=":C2_11_0" index="0" speed="8.01" length="14.13" width="3.50" shape="192.50,198.25 195.78,199.08 198.76,201.24 200.92,204.22 201.75,207.50"/>
    </edge>
    <edge id=":C3_0" function="internal">
        <lane id=":C3_0_0" index="0" speed="13.89" length="15.00" width="3.50" shape="207.50,301.75 192.50,301.75">
            <neigh lane=":C3_5_0"/>
        </lane>
    </edge>
    <edge id=":C3_1" function="internal">
        <lane id=":C3_1_0" index="0" speed="8.22" length="14.92" width="3.50" shape="207.50,301.75 203.45,301.17 200.56,299.44 198.83,296.55 198.25,292.50"/>
    </edge>
    <edge id=":C3_2" function="internal">
        <lane id=":C3_2_0" index="0" speed="6.62" length="9.27" width="3.50" shape="201.75,292.50 202.11,295.02 203.19,296.81 204.98,297.89 207.50,298.25"/>
    </edge>
    <edge id=":C3_3" function="internal">
        <lane id=":C3_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="201.75,292.50 201.17,296.55 199.44,299.44 196.55,301.17 192.50,301.75"/>
    </edge>
    <edge id=":C3_4" function="internal">
        <lane id=":C3_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="192.50,298.25 195.02,297.89 196.81,296.81 197.89,295.02 198.25,292.50"/>
    </edge>
    <edge id=":C3_5" function="internal">
        <lane id=":C3_5_0" index="0" speed="13.89" length="15.00" width="3.50" shape="192.50,298.25 207.50,298.25">
            <neigh lane=":C3_0_0"/>
        </lane>
    </edge>
    <edge id=":D0_0" function="internal">
        <lane id=":D0_0_0" index="0" speed="4.08" length="2.82" width="3.50" shape="298.25,3.50 298.14,2.73 297.81,2.19 297.27,1.86 296.50,1.75"/>
    </edge>
    <edge id=":D0_1" function="internal">
        <lane id=":D0_1_0" index="0" speed="6.36" length="8.47" width="3.50" shape="296.50,-1.75 298.80,-1.42 300.44,-0.44 301.42,1.20 301.75,3.50"/>
    </edge>
    <edge id=":D1_0" function="internal">
        <lane id=":D1_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="298.25,107.50 297.89,104.98 296.81,103.19 295.02,102.11 292.50,101.75"/>
    </edge>
    <edge id=":D1_1" function="internal">
        <lane id=":D1_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="298.25,107.50 298.25,92.50">
            <neigh lane=":D1_2_0"/>
        </lane>
    </edge>
    <edge id=":D1_2" function="internal">
        <lane id=":D1_2_0" index="0" speed="13.89" length="15.00" width="3.50" shape="301.75,92.50 301.75,107.50">
            <neigh lane=":D1_1_0"/>
        </lane>
    </edge>
    <edge id=":D1_3" function="internal">
        <lane id=":D1_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="301.75,92.50 301.17,96.55 299.44,99.44 296.55,101.17 292.50,101.75"/>
    </edge>
    <edge id=":D1_4" function="internal">
        <lane id=":D1_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="292.50,98.25 295.02,97.89 296.81,96.81 297.89,95.02 298.25,92.50"/>
    </edge>
    <edge id=":D1_5" function="internal">
        <lane id=":D1_5_0" index="0" speed="8.22" length="14.92" width="3.50" shape="292.50,98.25 296.55,98.83 299.44,100.56 301.17,103.45 301.75,107.50"/>
    </edge>
    <edge id=":D2_0" function="internal">
        <lane id=":D2_0_0" index="0" speed="6.62" length="9.27" width="3.50" shape="298.25,207.50 297.89,204.98 296.81,203.19 295.02,202.11 292.50,201.75"/>
    </edge>
    <edge id=":D2_1" function="internal">
        <lane id=":D2_1_0" index="0" speed="13.89" length="15.00" width="3.50" shape="298.25,207.50 298.25,192.50">
            <neigh lane=":D2_2_0"/>
        </lane>
    </edge>
    <edge id=":D2_2" function="internal">
        <lane id=":D2_2_0" index="0" speed="13.89" length="15.00" width="3.50" shape="301.75,192.50 301.75,207.50">
            <neigh lane=":D2_1_0"/>
        </lane>
    </edge>
    <edge id=":D2_3" function="internal">
        <lane id=":D2_3_0" index="0" speed="8.22" length="14.92" width="3.50" shape="301.75,192.50 301.17,196.55 299.44,199.44 296.55,201.17 292.50,201.75"/>
    </edge>
    <edge id=":D2_4" function="internal">
        <lane id=":D2_4_0" index="0" speed="6.62" length="9.27" width="3.50" shape="292.50,198.25 295.02,197.89 296.81,196.81 297.89,195.02 298.25,192.50"/>
    </edge>
    <edge id=":D2_5" function="internal">
        <lane id=":D2_5_0" index="0" speed="8.22" length="14.92" width="3.50" shape="292.50,198.25 296.55,198.83 299.44,200.56 301.17,203.45 301.75,207.50"/>
    </edge>
    <edge id=":D3_0" function="internal">
        <lane id=":D3_0_0" index="0" speed="6.36" length="8.47" width="3.50" shape="301.75,296.50 301.42,298.80 300.44,300.44 298.80,301.42 296.50,301.75"/>
    </edge>
    <edge id=":D3_1" function="internal">
        <lane id=":D3_1_0" index="0" speed="4.08" length="2.82" width="3.50" shape="296.50,298.25 297.27,298.14 297.81,297.81 298.14,297.27 298.25,296.50"/>
    </edge>

    <edge id="A0A1" from="A0" to="A1" priority="1">
        <lane id="A0A1_0" index="0" speed="13.89" length="89.00" width="3.50" shape="1.75,3.50 1.75,92.50">
            <neigh lane="A1A0_0"/>
        </lane>
    </edge>
    <edge id="A0B0" from="A0" to="B0" priority="2">
        <lane id="A0B0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="3.50,-1.75 92.50,-1.75">
            <neigh lane="B0A0_0"/>
        </lane>
    </edge>
    <edge id="A1A0" from="A1" to="A0" priority="1">
        <lane id="A1A0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="-1.75,92.50 -1.75,3.50">
            <neigh lane="A0A1_0"/>
        </lane>
    </edge>
    <edge id="A1A2" from="A1" to="A2" priority="1">
        <lane id="A1A2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="1.75,107.50 1.75,192.50">
            <neigh lane="A2A1_0"/>
        </lane>
    </edge>
    <edge id="A1B1" from="A1" to="B1" priority="3">
        <lane id="A1B1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="7.50,98.25 92.50,98.25">
            <neigh lane="B1A1_0"/>
        </lane>
    </edge>
    <edge id="A2A1" from="A2" to="A1" priority="1">
        <lane id="A2A1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="-1.75,192.50 -1.75,107.50">
            <neigh lane="A1A2_0"/>
        </lane>
    </edge>
    <edge id="A2A3" from="A2" to="A3" priority="1">
        <lane id="A2A3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="1.75,207.50 1.75,296.50">
            <neigh lane="A3A2_0"/>
        </lane>
    </edge>
    <edge id="A2B2" from="A2" to="B2" priority="1">
        <lane id="A2B2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="7.50,198.25 92.50,198.25">
            <neigh lane="B2A2_0"/>
        </lane>
    </edge>
    <edge id="A3A2" from="A3" to="A2" priority="1">
        <lane id="A3A2_0" index="0" speed="13.89" length="89.00" width="3.50" shape="-1.75,296.50 -1.75,207.50">
            <neigh lane="A2A3_0"/>
        </lane>
    </edge>
    <edge id="A3B3" from="A3" to="B3" priority="1">
        <lane id="A3B3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="3.50,298.25 92.50,298.25">
            <neigh lane="B3A3_0"/>
        </lane>
    </edge>
    <edge id="B0A0" from="B0" to="A0" priority="2">
        <lane id="B0A0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="92.50,1.75 3.50,1.75">
            <neigh lane="A0B0_0"/>
        </lane>
    </edge>
    <edge id="B0B1" from="B0" to="B1" priority="1">
        <lane id="B0B1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="101.75,7.50 101.75,92.50">
            <neigh lane="B1B0_0"/>
        </lane>
    </edge>
    <edge id="B0C0" from="B0" to="C0" priority="2">
        <lane id="B0C0_0" index="0" speed="13.89" length="85.00" width="3.50" shape="107.50,-1.75 192.50,-1.75">
            <neigh lane="C0B0_0"/>
        </lane>
    </edge>
    <edge id="B1A1" from="B1" to="A1" priority="3">
        <lane id="B1A1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="92.50,101.75 7.50,101.75">
            <neigh lane="A1B1_0"/>
        </lane>
    </edge>
    <edge id="B1B0" from="B1" to="B0" priority="1">
        <lane id="B1B0_0" index="0" speed="13.89" length="85.00" width="3.50" shape="98.25,92.50 98.25,7.50">
            <neigh lane="B0B1_0"/>
        </lane>
    </edge>
    <edge id="B1B2" from="B1" to="B2" priority="1">
        <lane id="B1B2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="101.75,107.50 101.75,192.50">
            <neigh lane="B2B1_0"/>
        </lane>
    </edge>
    <edge id="B1C1" from="B1" to="C1" priority="3">
        <lane id="B1C1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="107.50,98.25 192.50,98.25">
            <neigh lane="C1B1_0"/>
        </lane>
    </edge>
    <edge id="B2A2" from="B2" to="A2" priority="1">
        <lane id="B2A2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="92.50,201.75 7.50,201.75">
            <neigh lane="A2B2_0"/>
        </lane>
    </edge>
    <edge id="B2B1" from="B2" to="B1" priority="1">
        <lane id="B2B1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="98.25,192.50 98.25,107.50">
            <neigh lane="B1B2_0"/>
        </lane>
    </edge>
    <edge id="B2B3" from="B2" to="B3" priority="1">
        <lane id="B2B3_0" index="0" speed="13.89" length="85.00" width="3.50" shape="101.75,207.50 101.75,292.50">
            <neigh lane="B3B2_0"/>
        </lane>
    </edge>
    <edge id="B2C2" from="B2" to="C2" priority="1">
        <lane id="B2C2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="107.50,198.25 192.50,198.25">
            <neigh lane="C2B2_0"/>
        </lane>
    </edge>
    <edge id="B3A3" from="B3" to="A3" priority="1">
        <lane id="B3A3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="92.50,301.75 3.50,301.75">
            <neigh lane="A3B3_0"/>
        </lane>
    </edge>
    <edge id="B3B2" from="B3" to="B2" priority="1">
        <lane id="B3B2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="98.25,292.50 98.25,207.50">
            <neigh lane="B2B3_0"/>
        </lane>
    </edge>
    <edge id="B3C3" from="B3" to="C3" priority="1">
        <lane id="B3C3_0" index="0" speed="13.89" length="85.00" width="3.50" shape="107.50,298.25 192.50,298.25">
            <neigh lane="C3B3_0"/>
        </lane>
    </edge>
    <edge id="C0B0" from="C0" to="B0" priority="2">
        <lane id="C0B0_0" index="0" speed="13.89" length="85.00" width="3.50" shape="192.50,1.75 107.50,1.75">
            <neigh lane="B0C0_0"/>
        </lane>
    </edge>
    <edge id="C0C1" from="C0" to="C1" priority="1">
        <lane id="C0C1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="201.75,7.50 201.75,92.50">
            <neigh lane="C1C0_0"/>
        </lane>
    </edge>
    <edge id="C0D0" from="C0" to="D0" priority="2">
        <lane id="C0D0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="207.50,-1.75 296.50,-1.75">
            <neigh lane="D0C0_0"/>
        </lane>
    </edge>
    <edge id="C1B1" from="C1" to="B1" priority="3">
        <lane id="C1B1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="192.50,101.75 107.50,101.75">
            <neigh lane="B1C1_0"/>
        </lane>
    </edge>
    <edge id="C1C0" from="C1" to="C0" priority="1">
        <lane id="C1C0_0" index="0" speed="13.89" length="85.00" width="3.50" shape="198.25,92.50 198.25,7.50">
            <neigh lane="C0C1_0"/>
        </lane>
    </edge>
    <edge id="C1C2" from="C1" to="C2" priority="1">
        <lane id="C1C2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="201.75,107.50 201.75,192.50">
            <neigh lane="C2C1_0"/>
        </lane>
    </edge>
    <edge id="C1D1" from="C1" to="D1" priority="3">
        <lane id="C1D1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="207.50,98.25 292.50,98.25">
            <neigh lane="D1C1_0"/>
        </lane>
    </edge>
    <edge id="C2B2" from="C2" to="B2" priority="1">
        <lane id="C2B2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="192.50,201.75 107.50,201.75">
            <neigh lane="B2C2_0"/>
        </lane>
    </edge>
    <edge id="C2C1" from="C2" to="C1" priority="1">
        <lane id="C2C1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="198.25,192.50 198.25,107.50">
            <neigh lane="C1C2_0"/>
        </lane>
    </edge>
    <edge id="C2C3" from="C2" to="C3" priority="1">
        <lane id="C2C3_0" index="0" speed="13.89" length="85.00" width="3.50" shape="201.75,207.50 201.75,292.50">
            <neigh lane="C3C2_0"/>
        </lane>
    </edge>
    <edge id="C2D2" from="C2" to="D2" priority="1">
        <lane id="C2D2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="207.50,198.25 292.50,198.25">
            <neigh lane="D2C2_0"/>
        </lane>
    </edge>
    <edge id="C3B3" from="C3" to="B3" priority="1">
        <lane id="C3B3_0" index="0" speed="13.89" length="85.00" width="3.50" shape="192.50,301.75 107.50,301.75">
            <neigh lane="B3C3_0"/>
        </lane>
    </edge>
    <edge id="C3C2" from="C3" to="C2" priority="1">
        <lane id="C3C2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="198.25,292.50 198.25,207.50">
            <neigh lane="C2C3_0"/>
        </lane>
    </edge>
    <edge id="C3D3" from="C3" to="D3" priority="1">
        <lane id="C3D3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="207.50,298.25 296.50,298.25">
            <neigh lane="D3C3_0"/>
        </lane>
    </edge>
    <edge id="D0C0" from="D0" to="C0" priority="2">
        <lane id="D0C0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="296.50,1.75 207.50,1.75">
            <neigh lane="C0D0_0"/>
        </lane>
    </edge>
    <edge id="D0D1" from="D0" to="D1" priority="1">
        <lane id="D0D1_0" index="0" speed="13.89" length="89.00" width="3.50" shape="301.75,3.50 301.75,92.50">
            <neigh lane="D1D0_0"/>
        </lane>
    </edge>
    <edge id="D1C1" from="D1" to="C1" priority="3">
        <lane id="D1C1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="292.50,101.75 207.50,101.75">
            <neigh lane="C1D1_0"/>
        </lane>
    </edge>
    <edge id="D1D0" from="D1" to="D0" priority="1">
        <lane id="D1D0_0" index="0" speed="13.89" length="89.00" width="3.50" shape="298.25,92.50 298.25,3.50">
            <neigh lane="D0D1_0"/>
        </lane>
    </edge>
    <edge id="D1D2" from="D1" to="D2" priority="1">
        <lane id="D1D2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="301.75,107.50 301.75,192.50">
            <neigh lane="D2D1_0"/>
        </lane>
    </edge>
    <edge id="D2C2" from="D2" to="C2" priority="1">
        <lane id="D2C2_0" index="0" speed="13.89" length="85.00" width="3.50" shape="292.50,201.75 207.50,201.75">
            <neigh lane="C2D2_0"/>
        </lane>
    </edge>
    <edge id="D2D1" from="D2" to="D1" priority="1">
        <lane id="D2D1_0" index="0" speed="13.89" length="85.00" width="3.50" shape="298.25,192.50 298.25,107.50">
            <neigh lane="D1D2_0"/>
        </lane>
    </edge>
    <edge id="D2D3" from="D2" to="D3" priority="1">
        <lane id="D2D3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="301.75,207.50 301.75,296.50">
            <neigh lane="D3D2_0"/>
        </lane>
    </edge>
    <edge id="D3C3" from="D3" to="C3" priority="1">
        <lane id="D3C3_0" index="0" speed="13.89" length="89.00" width="3.50" shape="296.50,301.75 207.50,301.75">
            <neigh lane="C3D3_0"/>
        </lane>
    </edge>
    <edge id="D3D2" from="D3" to="D2" priority="1">
        <lane id="D3D2_0" index="0" speed="13.89" length="89.00" width="3.50" shape="298.25,296.50 298.25,207.50">
            <neigh lane="D2D3_0"/>
        </lane>
    </edge>

    <junction id="A0" type="priority" x="0.00" y="0.00" incLanes="A1A0_0 B0A0_0" intLanes=":A0_0_0 :A0_1_0" shape="-3.50,3.50 3.50,3.50 3.50,-3.50 1.36,-3.31 -0.39,-2.72 -1.75,-1.75 -2.72,-0.39 -3.31,1.36">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="A1" type="priority" x="0.00" y="100.00" incLanes="A2A1_0 B1A1_0 A0A1_0" intLanes=":A1_0_0 :A1_1_0 :A1_2_0 :A1_3_0 :A1_4_0 :A1_5_0" shape="-3.50,107.50 3.50,107.50 3.94,105.28 4.50,104.50 5.28,103.94 6.28,103.61 7.50,103.50 7.50,96.50 5.28,96.06 4.50,95.50 3.94,94.72 3.61,93.72 3.50,92.50 -3.50,92.50">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="0"/>
    </junction>
    <junction id="A2" type="right_before_left" x="0.00" y="200.00" incLanes="A3A2_0 B2A2_0 A1A2_0" intLanes=":A2_0_0 :A2_1_0 :A2_2_0 :A2_3_0 :A2_4_0 :A2_5_0" shape="-3.50,207.50 3.50,207.50 3.94,205.28 4.50,204.50 5.28,203.94 6.28,203.61 7.50,203.50 7.50,196.50 5.28,196.06 4.50,195.50 3.94,194.72 3.61,193.72 3.50,192.50 -3.50,192.50">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="0"/>
    </junction>
    <junction id="A3" type="priority" x="0.00" y="300.00" incLanes="B3A3_0 A2A3_0" intLanes=":A3_0_0 :A3_1_0" shape="3.50,303.50 3.50,296.50 -3.50,296.50 -3.31,298.64 -2.72,300.39 -1.75,301.75 -0.39,302.72 1.36,303.31">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="B0" type="priority" x="100.00" y="0.00" incLanes="B1B0_0 C0B0_0 A0B0_0" intLanes=":B0_0_0 :B0_1_0 :B0_2_0 :B0_3_0 :B0_4_0 :B0_6_0" shape="96.50,7.50 103.50,7.50 103.94,5.28 104.50,4.50 105.28,3.94 106.28,3.61 107.50,3.50 107.50,-3.50 92.50,-3.50 92.50,3.50 94.72,3.94 95.50,4.50 96.06,5.28 96.39,6.28">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="B1" type="priority" x="100.00" y="100.00" incLanes="B2B1_0 C1B1_0 B0B1_0 A1B1_0" intLanes=":B1_0_0 :B1_1_0 :B1_2_0 :B1_3_0 :B1_4_0 :B1_12_0 :B1_6_0 :B1_7_0 :B1_8_0 :B1_9_0 :B1_10_0 :B1_13_0" shape="96.50,107.50 103.50,107.50 103.94,105.28 104.50,104.50 105.28,103.94 106.28,103.61 107.50,103.50 107.50,96.50 105.28,96.06 104.50,95.50 103.94,94.72 103.61,93.72 103.50,92.50 96.50,92.50 96.06,94.72 95.50,95.50 94.72,96.06 93.72,96.39 92.50,96.50 92.50,103.50 94.72,103.94 95.50,104.50 96.06,105.28 96.39,106.28">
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
    <junction id="B2" type="right_before_left" x="100.00" y="200.00" incLanes="B3B2_0 C2B2_0 B1B2_0 A2B2_0" intLanes=":B2_0_0 :B2_1_0 :B2_2_0 :B2_3_0 :B2_4_0 :B2_5_0 :B2_6_0 :B2_7_0 :B2_8_0 :B2_9_0 :B2_10_0 :B2_11_0" shape="96.50,207.50 103.50,207.50 103.94,205.28 104.50,204.50 105.28,203.94 106.28,203.61 107.50,203.50 107.50,196.50 105.28,196.06 104.50,195.50 103.94,194.72 103.61,193.72 103.50,192.50 96.50,192.50 96.06,194.72 95.50,195.50 94.72,196.06 93.72,196.39 92.50,196.50 92.50,203.50 94.72,203.94 95.50,204.50 96.06,205.28 96.39,206.28">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011000000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000110" foes="011110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000111000000" foes="000111100110" cont="0"/>
        <request index="11" response="000110011000" foes="000110011110" cont="0"/>
    </junction>
    <junction id="B3" type="right_before_left" x="100.00" y="300.00" incLanes="C3B3_0 B2B3_0 A3B3_0" intLanes=":B3_0_0 :B3_1_0 :B3_2_0 :B3_3_0 :B3_4_0 :B3_5_0" shape="107.50,303.50 107.50,296.50 105.28,296.06 104.50,295.50 103.94,294.72 103.61,293.72 103.50,292.50 96.50,292.50 96.06,294.72 95.50,295.50 94.72,296.06 93.72,296.39 92.50,296.50 92.50,303.50">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="0"/>
    </junction>
    <junction id="C0" type="priority" x="200.00" y="0.00" incLanes="C1C0_0 D0C0_0 B0C0_0" intLanes=":C0_0_0 :C0_1_0 :C0_2_0 :C0_3_0 :C0_4_0 :C0_6_0" shape="196.50,7.50 203.50,7.50 203.94,5.28 204.50,4.50 205.28,3.94 206.28,3.61 207.50,3.50 207.50,-3.50 192.50,-3.50 192.50,3.50 194.72,3.94 195.50,4.50 196.06,5.28 196.39,6.28">
        <request index="0" response="001000" foes="001000" cont="0"/>
        <request index="1" response="111000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000000" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="1"/>
    </junction>
    <junction id="C1" type="priority" x="200.00" y="100.00" incLanes="C2C1_0 D1C1_0 C0C1_0 B1C1_0" intLanes=":C1_0_0 :C1_1_0 :C1_2_0 :C1_3_0 :C1_4_0 :C1_12_0 :C1_6_0 :C1_7_0 :C1_8_0 :C1_9_0 :C1_10_0 :C1_13_0" shape="196.50,107.50 203.50,107.50 203.94,105.28 204.50,104.50 205.28,103.94 206.28,103.61 207.50,103.50 207.50,96.50 205.28,96.06 204.50,95.50 203.94,94.72 203.61,93.72 203.50,92.50 196.50,92.50 196.06,94.72 195.50,95.50 194.72,96.06 193.72,96.39 192.50,96.50 192.50,103.50 194.72,103.94 195.50,104.50 196.06,105.28 196.39,106.28">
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
    <junction id="C2" type="right_before_left" x="200.00" y="200.00" incLanes="C3C2_0 D2C2_0 C1C2_0 B2C2_0" intLanes=":C2_0_0 :C2_1_0 :C2_2_0 :C2_3_0 :C2_4_0 :C2_5_0 :C2_6_0 :C2_7_0 :C2_8_0 :C2_9_0 :C2_10_0 :C2_11_0" shape="196.50,207.50 203.50,207.50 203.94,205.28 204.50,204.50 205.28,203.94 206.28,203.61 207.50,203.50 207.50,196.50 205.28,196.06 204.50,195.50 203.94,194.72 203.61,193.72 203.50,192.50 196.50,192.50 196.06,194.72 195.50,195.50 194.72,196.06 193.72,196.39 192.50,196.50 192.50,203.50 194.72,203.94 195.50,204.50 196.06,205.28 196.39,206.28">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="111000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="110011000000" foes="110011110000" cont="0"/>
        <request index="3"  response="000000000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000000000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011000000110" foes="011110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000111000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000110011" foes="110000110011" cont="0"/>
        <request index="9"  response="000000000000" foes="000000100010" cont="0"/>
        <request index="10" response="000111000000" foes="000111100110" cont="0"/>
        <request index="11" response="000110011000" foes="000110011110" cont="0"/>
    </junction>
    <junction id="C3" type="right_before_left" x="200.00" y="300.00" incLanes="D3C3_0 C2C3_0 B3C3_0" intLanes=":C3_0_0 :C3_1_0 :C3_2_0 :C3_3_0 :C3_4_0 :C3_5_0" shape="207.50,303.50 207.50,296.50 205.28,296.06 204.50,295.50 203.94,294.72 203.61,293.72 203.50,292.50 196.50,292.50 196.06,294.72 195.50,295.50 194.72,296.06 193.72,296.39 192.50,296.50 192.50,303.50">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="0"/>
    </junction>
    <junction id="D0" type="priority" x="300.00" y="0.00" incLanes="D1D0_0 C0D0_0" intLanes=":D0_0_0 :D0_1_0" shape="296.50,3.50 303.50,3.50 303.31,1.36 302.72,-0.39 301.75,-1.75 300.39,-2.72 298.64,-3.31 296.50,-3.50">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="D1" type="priority" x="300.00" y="100.00" incLanes="D2D1_0 D0D1_0 C1D1_0" intLanes=":D1_0_0 :D1_1_0 :D1_2_0 :D1_3_0 :D1_4_0 :D1_5_0" shape="296.50,107.50 303.50,107.50 303.50,92.50 296.50,92.50 296.06,94.72 295.50,95.50 294.72,96.06 293.72,96.39 292.50,96.50 292.50,103.50 294.72,103.94 295.50,104.50 296.06,105.28 296.39,106.28">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="0"/>
        <request index="2" response="100000" foes="100000" cont="0"/>
        <request index="3" response="100011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="000000" foes="001110" cont="0"/>
    </junction>
    <junction id="D2" type="right_before_left" x="300.00" y="200.00" incLanes="D3D2_0 D1D2_0 C2D2_0" intLanes=":D2_0_0 :D2_1_0 :D2_2_0 :D2_3_0 :D2_4_0 :D2_5_0" shape="296.50,207.50 303.50,207.50 303.50,192.50 296.50,192.50 296.06,194.72 295.50,195.50 294.72,196.06 293.72,196.39 292.50,196.50 292.50,203.50 294.72,203.94 295.50,204.50 296.06,205.28 296.39,206.28">
        <request index="0" response="000000" foes="001000" cont="0"/>
        <request index="1" response="110000" foes="111000" cont="0"/>
        <request index="2" response="000000" foes="100000" cont="0"/>
        <request index="3" response="000011" foes="100011" cont="0"/>
        <request index="4" response="000000" foes="000010" cont="0"/>
        <request index="5" response="001100" foes="001110" cont="0"/>
    </junction>
    <junction id="D3" type="priority" x="300.00" y="300.00" incLanes="D2D3_0 C3D3_0" intLanes=":D3_0_0 :D3_1_0" shape="303.50,296.50 296.50,296.50 296.50,303.50 298.64,303.31 300.39,302.72 301.75,301.75 302.72,300.39 303.31,298.64">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>

    <junction id=":B0_6_0" type="internal" x="96.90" y="-0.96" incLanes=":B0_5_0 C0B0_0" intLanes=":B0_1_0 :B0_2_0 :B0_3_0"/>
    <junction id=":B1_12_0" type="internal" x="103.31" y="100.26" incLanes=":B1_5_0 A1B1_0" intLanes=":B1_1_0 :B1_2_0 :B1_7_0 :B1_8_0 :B1_9_0 :B1_10_0"/>
    <junction id=":B1_13_0" type="internal" x="96.69" y="99.74" incLanes=":B1_11_0 C1B1_0" intLanes=":B1_1_0 :B1_2_0 :B1_3_0 :B1_4_0 :B1_7_0 :B1_8_0"/>
    <junction id=":C0_6_0" type="internal" x="196.90" y="-0.96" incLanes=":C0_5_0 D0C0_0" intLanes=":C0_1_0 :C0_2_0 :C0_3_0"/>
    <junction id=":C1_12_0" type="internal" x="203.31" y="100.26" incLanes=":C1_5_0 B1C1_0" intLanes=":C1_1_0 :C1_2_0 :C1_7_0 :C1_8_0 :C1_9_0 :C1_10_0"/>
    <junction id=":C1_13_0" type="internal" x="196.69" y="99.74" incLanes=":C1_11_0 D1C1_0" intLanes=":C1_1_0 :C1_2_0 :C1_3_0 :C1_4_0 :C1_7_0 :C1_8_0"/>

    <connection from="A0A1" to="A1B1" fromLane="0" toLane="0" via=":A1_4_0" dir="r" state="M"/>
    <connection from="A0A1" to="A1A2" fromLane="0" toLane="0" via=":A1_5_0" dir="s" state="m"/>
    <connection from="A0B0" to="B0C0" fromLane="0" toLane="0" via=":B0_4_0" dir="s" state="M"/>
    <connection from="A0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_5_0" dir="l" state="m"/>
    <connection from="A1A0" to="A0B0" fromLane="0" toLane="0" via=":A0_0_0" dir="l" state="M"/>
    <connection from="A1A2" to="A2B2" fromLane="0" toLane="0" via=":A2_4_0" dir="r" state="M"/>
    <connection from="A1A2" to="A2A3" fromLane="0" toLane="0" via=":A2_5_0" dir="s" state="="/>
    <connection from="A1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_9_0" dir="r" state="M"/>
    <connection from="A1B1" to="B1C1" fromLane="0" toLane="0" via=":B1_10_0" dir="s" state="M"/>
    <connection from="A1B1" to="B1B2" fromLane="0" toLane="0" via=":B1_11_0" dir="l" state="m"/>
    <connection from="A2A1" to="A1A0" fromLane="0" toLane="0" via=":A1_0_0" dir="s" state="m"/>
    <connection from="A2A1" to="A1B1" fromLane="0" toLane="0" via=":A1_1_0" dir="l" state="m"/>
    <connection from="A2A3" to="A3B3" fromLane="0" toLane="0" via=":A3_1_0" dir="r" state="M"/>
    <connection from="A2B2" to="B2B1" fromLane="0" toLane="0" via=":B2_9_0" dir="r" state="M"/>
    <connection from="A2B2" to="B2C2" fromLane="0" toLane="0" via=":B2_10_0" dir="s" state="="/>
    <connection from="A2B2" to="B2B3" fromLane="0" toLane="0" via=":B2_11_0" dir="l" state="="/>
    <connection from="A3A2" to="A2A1" fromLane="0" toLane="0" via=":A2_0_0" dir="s" state="M"/>
    <connection from="A3A2" to="A2B2" fromLane="0" toLane="0" via=":A2_1_0" dir="l" state="="/>
    <connection from="A3B3" to="B3B2" fromLane="0" toLane="0" via=":B3_4_0" dir="r" state="M"/>
    <connection from="A3B3" to="B3C3" fromLane="0" toLane="0" via=":B3_5_0" dir="s" state="="/>
    <connection from="B0A0" to="A0A1" fromLane="0" toLane="0" via=":A0_1_0" dir="r" state="M"/>
    <connection from="B0B1" to="B1C1" fromLane="0" toLane="0" via=":B1_6_0" dir="r" state="m"/>
    <connection from="B0B1" to="B1B2" fromLane="0" toLane="0" via=":B1_7_0" dir="s" state="m"/>
    <connection from="B0B1" to="B1A1" fromLane="0" toLane="0" via=":B1_8_0" dir="l" state="m"/>
    <connection from="B0C0" to="C0D0" fromLane="0" toLane="0" via=":C0_4_0" dir="s" state="M"/>
    <connection from="B0C0" to="C0C1" fromLane="0" toLane="0" via=":C0_5_0" dir="l" state="m"/>
    <connection from="B1A1" to="A1A2" fromLane="0" toLane="0" via=":A1_2_0" dir="r" state="M"/>
    <connection from="B1A1" to="A1A0" fromLane="0" toLane="0" via=":A1_3_0" dir="l" state="M"/>
    <connection from="B1B0" to="B0A0" fromLane="0" toLane="0" via=":B0_0_0" dir="r" state="m"/>
    <connection from="B1B0" to="B0C0" fromLane="0" toLane="0" via=":B0_1_0" dir="l" state="m"/>
    <connection from="B1B2" to="B2C2" fromLane="0" toLane="0" via=":B2_6_0" dir="r" state="M"/>
    <connection from="B1B2" to="B2B3" fromLane="0" toLane="0" via=":B2_7_0" dir="s" state="="/>
    <connection from="B1B2" to="B2A2" fromLane="0" toLane="0" via=":B2_8_0" dir="l" state="="/>
    <connection from="B1C1" to="C1C0" fromLane="0" toLane="0" via=":C1_9_0" dir="r" state="M"/>
    <connection from="B1C1" to="C1D1" fromLane="0" toLane="0" via=":C1_10_0" dir="s" state="M"/>
    <connection from="B1C1" to="C1C2" fromLane="0" toLane="0" via=":C1_11_0" dir="l" state="m"/>
    <connection from="B2A2" to="A2A3" fromLane="0" toLane="0" via=":A2_2_0" dir="r" state="M"/>
    <connection from="B2A2" to="A2A1" fromLane="0" toLane="0" via=":A2_3_0" dir="l" state="="/>
    <connection from="B2B1" to="B1A1" fromLane="0" toLane="0" via=":B1_0_0" dir="r" state="m"/>
    <connection from="B2B1" to="B1B0" fromLane="0" toLane="0" via=":B1_1_0" dir="s" state="m"/>
    <connection from="B2B1" to="B1C1" fromLane="0" toLane="0" via=":B1_2_0" dir="l" state="m"/>
    <connection from="B2B3" to="B3C3" fromLane="0" toLane="0" via=":B3_2_0" dir="r" state="M"/>
    <connection from="B2B3" to="B3A3" fromLane="0" toLane="0" via=":B3_3_0" dir="l" state="="/>
    <connection from="B2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_9_0" dir="r" state="M"/>
    <connection from="B2C2" to="C2D2" fromLane="0" toLane="0" via=":C2_10_0" dir="s" state="="/>
    <connection from="B2C2" to="C2C3" fromLane="0" toLane="0" via=":C2_11_0" dir="l" state="="/>
    <connection from="B3A3" to="A3A2" fromLane="0" toLane="0" via=":A3_0_0" dir="l" state="M"/>
    <connection from="B3B2" to="B2A2" fromLane="0" toLane="0" via=":B2_0_0" dir="r" state="M"/>
    <connection from="B3B2" to="B2B1" fromLane="0" toLane="0" via=":B2_1_0" dir="s" state="="/>
    <connection from="B3B2" to="B2C2" fromLane="0" toLane="0" via=":B2_2_0" dir="l" state="="/>
    <connection from="B3C3" to="C3C2" fromLane="0" toLane="0" via=":C3_4_0" dir="r" state="M"/>
    <connection from="B3C3" to="C3D3" fromLane="0" toLane="0" via=":C3_5_0" dir="s" state="="/>
    <connection from="C0B0" to="B0B1" fromLane="0" toLane="0" via=":B0_2_0" dir="r" state="M"/>
    <connection from="C0B0" to="B0A0" fromLane="0" toLane="0" via=":B0_3_0" dir="s" state="M"/>
    <connection from="C0C1" to="C1D1" fromLane="0" toLane="0" via=":C1_6_0" dir="r" state="m"/>
    <connection from="C0C1" to="C1C2" fromLane="0" toLane="0" via=":C1_7_0" dir="s" state="m"/>
    <connection from="C0C1" to="C1B1" fromLane="0" toLane="0" via=":C1_8_0" dir="l" state="m"/>
    <connection from="C0D0" to="D0D1" fromLane="0" toLane="0" via=":D0_1_0" dir="l" state="M"/>
    <connection from="C1B1" to="B1B2" fromLane="0" toLane="0" via=":B1_3_0" dir="r" state="M"/>
    <connection from="C1B1" to="B1A1" fromLane="0" toLane="0" via=":B1_4_0" dir="s" state="M"/>
    <connection from="C1B1" to="B1B0" fromLane="0" toLane="0" via=":B1_5_0" dir="l" state="m"/>
    <connection from="C1C0" to="C0B0" fromLane="0" toLane="0" via=":C0_0_0" dir="r" state="m"/>
    <connection from="C1C0" to="C0D0" fromLane="0" toLane="0" via=":C0_1_0" dir="l" state="m"/>
    <connection from="C1C2" to="C2D2" fromLane="0" toLane="0" via=":C2_6_0" dir="r" state="M"/>
    <connection from="C1C2" to="C2C3" fromLane="0" toLane="0" via=":C2_7_0" dir="s" state="="/>
    <connection from="C1C2" to="C2B2" fromLane="0" toLane="0" via=":C2_8_0" dir="l" state="="/>
    <connection from="C1D1" to="D1D0" fromLane="0" toLane="0" via=":D1_4_0" dir="r" state="M"/>
    <connection from="C1D1" to="D1D2" fromLane="0" toLane="0" via=":D1_5_0" dir="l" state="M"/>
    <connection from="C2B2" to="B2B3" fromLane="0" toLane="0" via=":B2_3_0" dir="r" state="M"/>
    <connection from="C2B2" to="B2A2" fromLane="0" toLane="0" via=":B2_4_0" dir="s" state="="/>
    <connection from="C2B2" to="B2B1" fromLane="0" toLane="0" via=":B2_5_0" dir="l" state="="/>
    <connection from="C2C1" to="C1B1" fromLane="0" toLane="0" via=":C1_0_0" dir="r" state="m"/>
    <connection from="C2C1" to="C1C0" fromLane="0" toLane="0" via=":C1_1_0" dir="s" state="m"/>
    <connection from="C2C1" to="C1D1" fromLane="0" toLane="0" via=":C1_2_0" dir="l" state="m"/>
    <connection from="C2C3" to="C3D3" fromLane="0" toLane="0" via=":C3_2_0" dir="r" state="M"/>
    <connection from="C2C3" to="C3B3" fromLane="0" toLane="0" via=":C3_3_0" dir="l" state="="/>
    <connection from="C2D2" to="D2D1" fromLane="0" toLane="0" via=":D2_4_0" dir="r" state="M"/>
    <connection from="C2D2" to="D2D3" fromLane="0" toLane="0" via=":D2_5_0" dir="l" state="="/>
    <connection from="C3B3" to="B3A3" fromLane="0" toLane="0" via=":B3_0_0" dir="s" state="M"/>
    <connection from="C3B3" to="B3B2" fromLane="0" toLane="0" via=":B3_1_0" dir="l" state="="/>
    <connection from="C3C2" to="C2B2" fromLane="0" toLane="0" via=":C2_0_0" dir="r" state="M"/>
    <connection from="C3C2" to="C2C1" fromLane="0" toLane="0" via=":C2_1_0" dir="s" state="="/>
    <connection from="C3C2" to="C2D2" fromLane="0" toLane="0" via=":C2_2_0" dir="l" state="="/>
    <connection from="C3D3" to="D3D2" fromLane="0" toLane="0" via=":D3_1_0" dir="r" state="M"/>
    <connection from="D0C0" to="C0C1" fromLane="0" toLane="0" via=":C0_2_0" dir="r" state="M"/>
    <connection from="D0C0" to="C0B0" fromLane="0" toLane="0" via=":C0_3_0" dir="s" state="M"/>
    <connection from="D0D1" to="D1D2" fromLane="0" toLane="0" via=":D1_2_0" dir="s" state="m"/>
    <connection from="D0D1" to="D1C1" fromLane="0" toLane="0" via=":D1_3_0" dir="l" state="m"/>
    <connection from="D1C1" to="C1C2" fromLane="0" toLane="0" via=":C1_3_0" dir="r" state="M"/>
    <connection from="D1C1" to="C1B1" fromLane="0" toLane="0" via=":C1_4_0" dir="s" state="M"/>
    <connection from="D1C1" to="C1C0" fromLane="0" toLane="0" via=":C1_5_0" dir="l" state="m"/>
    <connection from="D1D0" to="D0C0" fromLane="0" toLane="0" via=":D0_0_0" dir="r" state="M"/>
    <connection from="D1D2" to="D2D3" fromLane="0" toLane="0" via=":D2_2_0" dir="s" state="M"/>
    <connection from="D1D2" to="D2C2" fromLane="0" toLane="0" via=":D2_3_0" dir="l" state="="/>
    <connection from="D2C2" to="C2C3" fromLane="0" toLane="0" via=":C2_3_0" dir="r" state="M"/>
    <connection from="D2C2" to="C2B2" fromLane="0" toLane="0" via=":C2_4_0" dir="s" state="="/>
    <connection from="D2C2" to="C2C1" fromLane="0" toLane="0" via=":C2_5_0" dir="l" state="="/>
    <connection from="D2D1" to="D1C1" fromLane="0" toLane="0" via=":D1_0_0" dir="r" state="M"/>
    <connection from="D2D1" to="D1D0" fromLane="0" toLane="0" via=":D1_1_0" dir="s" state="m"/>
    <connection from="D2D3" to="D3C3" fromLane="0" toLane="0" via=":D3_0_0" dir="l" state="M"/>
    <connection from="D3C3" to="C3B3" fromLane="0" toLane="0" via=":C3_0_0" dir="s" state="M"/>
    <connection from="D3C3" to="C3C2" fromLane="0" toLane="0" via=":C3_1_0" dir="l" state="="/>
    <connection from="D3D2" to="D2C2" fromLane="0" toLane="0" via=":D2_0_0" dir="r" state="M"/>
    <connection from="D3D2" to="D2D1" fromLane="0" toLane="0" via=":D2_1_0" dir="s" state="="/>

    <connection from=":A0_0" to="A0B0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A0_1" to="A0A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_0" to="A1A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A1_1" to="A1B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_2" to="A1A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_3" to="A1A0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A1_4" to="A1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A1_5" to="A1A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_0" to="A2A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A2_1" to="A2B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_2" to="A2A3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_3" to="A2A1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A2_4" to="A2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":A2_5" to="A2A3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":A3_0" to="A3A2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":A3_1" to="A3B3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_0" to="B0A0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_1" to="B0C0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B0_2" to="B0B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B0_3" to="B0A0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_4" to="B0C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B0_5" to="B0B1" fromLane="0" toLane="0" via=":B0_6_0" dir="l" state="m"/>
    <connection from=":B0_6" to="B0B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_0" to="B1A1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_1" to="B1B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_2" to="B1C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_3" to="B1B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_4" to="B1A1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_5" to="B1B0" fromLane="0" toLane="0" via=":B1_12_0" dir="l" state="m"/>
    <connection from=":B1_12" to="B1B0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_6" to="B1C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_7" to="B1B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_8" to="B1A1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B1_9" to="B1B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B1_10" to="B1C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B1_11" to="B1B2" fromLane="0" toLane="0" via=":B1_13_0" dir="l" state="m"/>
    <connection from=":B1_13" to="B1B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_0" to="B2A2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_1" to="B2B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_2" to="B2C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_3" to="B2B3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_4" to="B2A2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_5" to="B2B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_6" to="B2C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_7" to="B2B3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_8" to="B2A2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B2_9" to="B2B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B2_10" to="B2C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B2_11" to="B2B3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B3_0" to="B3A3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B3_1" to="B3B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B3_2" to="B3C3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_3" to="B3A3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":B3_4" to="B3B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":B3_5" to="B3C3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_0" to="C0B0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_1" to="C0D0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C0_2" to="C0C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C0_3" to="C0B0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_4" to="C0D0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C0_5" to="C0C1" fromLane="0" toLane="0" via=":C0_6_0" dir="l" state="m"/>
    <connection from=":C0_6" to="C0C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_0" to="C1B1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_1" to="C1C0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_2" to="C1D1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_3" to="C1C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_4" to="C1B1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_5" to="C1C0" fromLane="0" toLane="0" via=":C1_12_0" dir="l" state="m"/>
    <connection from=":C1_12" to="C1C0" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_6" to="C1D1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_7" to="C1C2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_8" to="C1B1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C1_9" to="C1C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C1_10" to="C1D1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C1_11" to="C1C2" fromLane="0" toLane="0" via=":C1_13_0" dir="l" state="m"/>
    <connection from=":C1_13" to="C1C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_0" to="C2B2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_1" to="C2C1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_2" to="C2D2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_3" to="C2C3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_4" to="C2B2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_5" to="C2C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_6" to="C2D2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_7" to="C2C3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_8" to="C2B2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C2_9" to="C2C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C2_10" to="C2D2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C2_11" to="C2C3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C3_0" to="C3B3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C3_1" to="C3C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C3_2" to="C3D3" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_3" to="C3B3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C3_4" to="C3C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C3_5" to="C3D3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D0_0" to="D0C0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D0_1" to="D0D1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D1_0" to="D1C1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_1" to="D1D0" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_2" to="D1D2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D1_3" to="D1C1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D1_4" to="D1D0" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D1_5" to="D1D2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D2_0" to="D2C2" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_1" to="D2D1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_2" to="D2D3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":D2_3" to="D2C2" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D2_4" to="D2D1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":D2_5" to="D2D3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D3_0" to="D3C3" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":D3_1" to="D3D2" fromLane="0" toLane="0" dir="r" state="M"/>

</net>
