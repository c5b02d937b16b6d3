<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-16 20:31:20 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="teleport.nod.xml"/>
        <edge-files value="teleport.edg.xml"/>
    </input>

    <output>
        <output-file value="teleport.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="0.00,0.00,400.00,0.00" origBoundary="0.00,0.00,400.00,0.00" projParameter="!"/>

    <edge id=":e_0" function="internal">
        <lane id=":e_0_0" index="0" speed="8.45" length="0.10" shape="180.00,-1.60 180.00,-1.60"/>
    </edge>
    <edge id=":m_0" function="internal">
        <lane id=":m_0_0" index="0" speed="8.45" length="0.10" shape="100.00,-1.60 100.00,-1.60"/>
    </edge>

    <edge id="approach" from="w" to="m" priority="-1">
        <lane id="approach_0" index="0" speed="13.89" length="100.00" shape="0.00,-1.60 100.00,-1.60"/>
    </edge>
    <edge id="beyond" from="e" to="f" priority="-1">
        <lane id="beyond_0" index="0" speed="13.89" length="220.00" shape="180.00,-1.60 400.00,-1.60"/>
    </edge>
    <edge id="exit" from="m" to="e" priority="-1">
        <lane id="exit_0" index="0" speed="3.00" length="80.00" shape="100.00,-1.60 180.00,-1.60"/>
    </edge>

    <junction id="e" type="priority" x="180.00" y="0.00" incLanes="exit_0" intLanes=":e_0_0" shape="180.00,0.00 180.00,-3.20 180.00,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="f" type="dead_end" x="400.00" y="0.00" incLanes="beyond_0" intLanes="" shape="400.00,-3.20 400.00,0.00"/>
    <junction id="m" type="priority" x="100.00" y="0.00" incLanes="approach_0" intLanes=":m_0_0" shape="100.00,0.00 100.00,-3.20 100.00,0.00">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="w" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-3.20"/>

    <connection from="approach" to="exit" fromLane="0" toLane="0" via=":m_0_0" dir="s" state="M"/>
    <connection from="exit" to="beyond" fromLane="0" toLane="0" via=":e_0_0" dir="s" state="M"/>

    <connection from=":e_0" to="beyond" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":m_0" to="exit" fromLane="0" toLane="0" dir="s" state="M"/>

</net>
