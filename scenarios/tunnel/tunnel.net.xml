<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16 13:59:10 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="tunnel.nod.xml"/>
        <edge-files value="tunnel.edg.xml"/>
    </input>

    <output>
        <output-file value="tunnel.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,800.00,0.00" origBoundary="0.00,0.00,800.00,0.00" projParameter="!"/>

    <edge id=":exit_0" function="internal">
        <lane id=":exit_0_0" index="0" speed="25.00" length="0.10" width="3.50" shape="700.00,-5.25 700.00,-5.25"/>
        <lane id=":exit_0_1" index="1" speed="25.00" length="0.10" width="3.50" shape="700.00,-1.75 700.00,-1.75"/>
    </edge>
    <edge id=":portal_0" function="internal">
        <lane id=":portal_0_0" index="0" speed="25.00" length="0.10" width="3.50" shape="100.00,-5.25 100.00,-5.25"/>
        <lane id=":portal_0_1" index="1" speed="25.00" length="0.10" width="3.50" shape="100.00,-1.75 100.00,-1.75"/>
    </edge>

    <edge id="approach" from="w" to="portal" priority="-1">
        <lane id="approach_0" index="0" speed="27.78" length="100.00" width="3.50" shape="0.00,-5.25 100.00,-5.25"/>
        <lane id="approach_1" index="1" speed="27.78" length="100.00" width="3.50" shape="0.00,-1.75 100.00,-1.75"/>
    </edge>
    <edge id="away" from="exit" to="e" priority="-1">
        <lane id="away_0" index="0" speed="27.78" length="100.00" width="3.50" shape="700.00,-5.25 800.00,-5.25"/>
        <lane id="away_1" index="1" speed="27.78" length="100.00" width="3.50" shape="700.00,-1.75 800.00,-1.75"/>
    </edge>
    <edge id="tube" from="portal" to="exit" priority="-1">
        <lane id="tube_0" index="0" speed="22.22" length="600.00" width="3.50" shape="100.00,-5.25 700.00,-5.25"/>
        <lane id="tube_1" index="1" speed="22.22" length="600.00" width="3.50" shape="100.00,-1.75 700.00,-1.75"/>
    </edge>

    <junction id="e" type="dead_end" x="800.00" y="0.00" incLanes="away_0 away_1" intLanes="" shape="800.00,-7.00 800.00,0.00"/>
    <junction id="exit" type="priority" x="700.00" y="0.00" incLanes="tube_0 tube_1" intLanes=":exit_0_0 :exit_0_1" shape="700.00,0.00 700.00,-7.00 700.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="portal" type="priority" x="100.00" y="0.00" incLanes="approach_0 approach_1" intLanes=":portal_0_0 :portal_0_1" shape="100.00,0.00 100.00,-7.00 100.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="w" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-7.00"/>

    <connection from="approach" to="tube" fromLane="0" toLane="0" via=":portal_0_0" dir="s" state="M"/>
    <connection from="approach" to="tube" fromLane="1" toLane="1" via=":portal_0_1" dir="s" state="M"/>
    <connection from="tube" to="away" fromLane="0" toLane="0" via=":exit_0_0" dir="s" state="M"/>
    <connection from="tube" to="away" fromLane="1" toLane="1" via=":exit_0_1" dir="s" state="M"/>

    <connection from=":exit_0" to="away" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":exit_0" to="away" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":portal_0" to="tube" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":portal_0" to="tube" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
