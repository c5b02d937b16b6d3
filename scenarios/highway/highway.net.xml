<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 04:27:14 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="highway.nod.xml"/>
        <edge-files value="highway.edg.xml"/>
    </input>

    <output>
        <output-file value="highway.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.internal-link-detail value="20"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" junctionLinkDetail="20" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,3000.00,0.00" origBoundary="0.00,0.00,3000.00,0.00" projParameter="!"/>

    <edge id=":m1_0" function="internal">
        <lane id=":m1_0_0" index="0" speed="27.77" length="0.10" shape="900.00,-8.00 900.00,-8.00"/>
        <lane id=":m1_0_1" index="1" speed="27.77" length="0.10" shape="900.00,-4.80 900.00,-4.80"/>
        <lane id=":m1_0_2" index="2" speed="27.77" length="0.10" shape="900.00,-1.60 900.00,-1.60"/>
    </edge>
    <edge id=":m2_0" function="internal">
        <lane id=":m2_0_0" index="0" speed="27.77" length="0.10" shape="1500.00,-8.00 1500.00,-8.00"/>
        <lane id=":m2_0_1" index="1" speed="27.77" length="0.10" shape="1500.00,-4.80 1500.00,-4.80"/>
        <lane id=":m2_0_2" index="2" speed="27.77" length="0.10" shape="1500.00,-1.60 1500.00,-1.60"/>
    </edge>

    <edge id="fast_in" from="w" to="m1" priority="-1">
        <lane id="fast_in_0" index="0" speed="33.33" length="900.00" shape="0.00,-8.00 900.00,-8.00"/>
        <lane id="fast_in_1" index="1" speed="33.33" length="900.00" shape="0.00,-4.80 900.00,-4.80"/>
        <lane id="fast_in_2" index="2" speed="33.33" length="900.00" shape="0.00,-1.60 900.00,-1.60"/>
    </edge>
    <edge id="fast_out" from="m2" to="e" priority="-1">
        <lane id="fast_out_0" index="0" speed="33.33" length="1500.00" shape="1500.00,-8.00 3000.00,-8.00"/>
        <lane id="fast_out_1" index="1" speed="33.33" length="1500.00" shape="1500.00,-4.80 3000.00,-4.80"/>
        <lane id="fast_out_2" index="2" speed="33.33" length="1500.00" shape="1500.00,-1.60 3000.00,-1.60"/>
    </edge>
    <edge id="slow" from="m1" to="m2" priority="-1">
        <lane id="slow_0" index="0" speed="22.22" length="600.00" shape="900.00,-8.00 1500.00,-8.00"/>
        <lane id="slow_1" index="1" speed="22.22" length="600.00" shape="900.00,-4.80 1500.00,-4.80"/>
        <lane id="slow_2" index="2" speed="22.22" length="600.00" shape="900.00,-1.60 1500.00,-1.60"/>
    </edge>

    <junction id="e" type="dead_end" x="3000.00" y="0.00" incLanes="fast_out_0 fast_out_1 fast_out_2" intLanes="" shape="3000.00,-9.60 3000.00,0.00"/>
    <junction id="m1" type="priority" x="900.00" y="0.00" incLanes="fast_in_0 fast_in_1 fast_in_2" intLanes=":m1_0_0 :m1_0_1 :m1_0_2" shape="900.00,0.00 900.00,-9.60 900.00,0.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="m2" type="priority" x="1500.00" y="0.00" incLanes="slow_0 slow_1 slow_2" intLanes=":m2_0_0 :m2_0_1 :m2_0_2" shape="1500.00,0.00 1500.00,-9.60 1500.00,0.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="w" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-9.60"/>

    <connection from="fast_in" to="slow" fromLane="0" toLane="0" via=":m1_0_0" dir="s" state="M"/>
    <connection from="fast_in" to="slow" fromLane="1" toLane="1" via=":m1_0_1" dir="s" state="M"/>
    <connection from="fast_in" to="slow" fromLane="2" toLane="2" via=":m1_0_2" dir="s" state="M"/>
    <connection from="slow" to="fast_out" fromLane="0" toLane="0" via=":m2_0_0" dir="s" state="M"/>
    <connection from="slow" to="fast_out" fromLane="1" toLane="1" via=":m2_0_1" dir="s" state="M"/>
    <connection from="slow" to="fast_out" fromLane="2" toLane="2" via=":m2_0_2" dir="s" state="M"/>

    <connection from=":m1_0" to="slow" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":m1_0" to="slow" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":m1_0" to="slow" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":m2_0" to="fast_out" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":m2_0" to="fast_out" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":m2_0" to="fast_out" fromLane="2" toLane="2" dir="s" state="M"/>

</net>
