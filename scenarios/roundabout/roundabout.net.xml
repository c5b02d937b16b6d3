<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 04:27:15 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="roundabout.nod.xml"/>
        <edge-files value="roundabout.edg.xml"/>
    </input>

    <output>
        <output-file value="roundabout.net.xml"/>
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

    <location netOffset="0.00,0.00" convBoundary="-200.00,-200.00,200.00,200.00" origBoundary="-200.00,-200.00,200.00,200.00" projParameter="!"/>

    <edge id=":rE_0" function="internal">
        <lane id=":rE_0_0" index="0" speed="7.00" length="8.50" shape="31.60,1.60 31.12,1.61 30.67,1.66 30.23,1.73 29.81,1.82 29.41,1.95 29.02,2.10 28.66,2.29 28.31,2.49 27.98,2.73 27.67,3.00 27.37,3.29 27.09,3.61 26.84,3.96 26.59,4.34 26.37,4.75 26.17,5.18 25.98,5.64 25.81,6.13 25.66,6.65"/>
    </edge>
    <edge id=":rE_1" function="internal">
        <lane id=":rE_1_0" index="0" speed="7.00" length="8.50" shape="25.66,-6.65 25.81,-6.13 25.98,-5.64 26.17,-5.18 26.37,-4.75 26.59,-4.34 26.84,-3.96 27.09,-3.61 27.37,-3.29 27.67,-3.00 27.98,-2.73 28.31,-2.49 28.66,-2.29 29.02,-2.10 29.41,-1.95 29.81,-1.82 30.23,-1.73 30.67,-1.66 31.12,-1.61 31.60,-1.60"/>
    </edge>
    <edge id=":rE_2" function="internal">
        <lane id=":rE_2_0" index="0" speed="8.33" length="13.48" shape="25.66,-6.65 25.85,-5.89 26.02,-5.16 26.17,-4.44 26.30,-3.73 26.41,-3.04 26.50,-2.35 26.56,-1.68 26.61,-1.00 26.63,-0.33 26.63,0.33 26.61,1.00 26.56,1.68 26.50,2.35 26.41,3.04 26.30,3.73 26.17,4.44 26.02,5.16 25.85,5.89 25.66,6.65"/>
    </edge>
    <edge id=":rN_0" function="internal">
        <lane id=":rN_0_0" index="0" speed="7.00" length="8.50" shape="-1.60,31.60 -1.61,31.12 -1.66,30.67 -1.73,30.23 -1.82,29.81 -1.95,29.41 -2.10,29.02 -2.29,28.66 -2.49,28.31 -2.73,27.98 -3.00,27.67 -3.29,27.37 -3.61,27.09 -3.96,26.84 -4.34,26.59 -4.75,26.37 -5.18,26.17 -5.64,25.98 -6.13,25.81 -6.65,25.66"/>
    </edge>
    <edge id=":rN_1" function="internal">
        <lane id=":rN_1_0" index="0" speed="7.00" length="8.50" shape="6.65,25.66 6.13,25.81 5.64,25.98 5.18,26.17 4.75,26.37 4.34,26.59 3.96,26.84 3.61,27.09 3.29,27.37 3.00,27.67 2.73,27.98 2.49,28.31 2.29,28.66 2.10,29.02 1.95,29.41 1.82,29.81 1.73,30.23 1.66,30.67 1.61,31.12 1.60,31.60"/>
    </edge>
    <edge id=":rN_2" function="internal">
        <lane id=":rN_2_0" index="0" speed="8.33" length="13.48" shape="6.65,25.66 5.89,25.85 5.16,26.02 4.44,26.17 3.73,26.30 3.04,26.41 2.35,26.50 1.68,26.56 1.00,26.61 0.33,26.63 -0.33,26.63 -1.00,26.61 -1.68,26.56 -2.35,26.50 -3.04,26.41 -3.73,26.30 -4.44,26.17 -5.16,26.02 -5.89,25.85 -6.65,25.66"/>
    </edge>
    <edge id=":rS_0" function="internal">
        <lane id=":rS_0_0" index="0" speed="7.00" length="8.50" shape="1.60,-31.60 1.61,-31.12 1.66,-30.67 1.73,-30.23 1.82,-29.81 1.95,-29.41 2.10,-29.02 2.29,-28.66 2.49,-28.31 2.73,-27.98 3.00,-27.67 3.29,-27.37 3.61,-27.09 3.96,-26.84 4.34,-26.59 4.75,-26.37 5.18,-26.17 5.64,-25.98 6.13,-25.81 6.65,-25.66"/>
    </edge>
    <edge id=":rS_1" function="internal">
        <lane id=":rS_1_0" index="0" speed="7.00" length="8.50" shape="-6.65,-25.66 -6.13,-25.81 -5.64,-25.98 -5.18,-26.17 -4.75,-26.37 -4.34,-26.59 -3.96,-26.84 -3.61,-27.09 -3.29,-27.37 -3.00,-27.67 -2.73,-27.98 -2.49,-28.31 -2.29,-28.66 -2.10,-29.02 -1.95,-29.41 -1.82,-29.81 -1.73,-30.23 -1.66,-30.67 -1.61,-31.12 -1.60,-31.60"/>
    </edge>
    <edge id=":rS_2" function="internal">
        <lane id=":rS_2_0" index="0" speed="8.33" length="13.48" shape="-6.65,-25.66 -5.89,-25.85 -5.16,-26.02 -4.44,-26.17 -3.73,-26.30 -3.04,-26.41 -2.35,-26.50 -1.68,-26.56 -1.00,-26.61 -0.33,-26.63 0.33,-26.63 1.00,-26.61 1.68,-26.56 2.35,-26.50 3.04,-26.41 3.73,-26.30 4.44,-26.17 5.16,-26.02 5.89,-25.85 6.65,-25.66"/>
    </edge>
    <edge id=":rW_0" function="internal">
        <lane id=":rW_0_0" index="0" speed="7.00" length="8.50" shape="-25.66,6.65 -25.81,6.13 -25.98,5.64 -26.17,5.18 -26.37,4.75 -26.59,4.34 -26.84,3.96 -27.09,3.61 -27.37,3.29 -27.67,3.00 -27.98,2.73 -28.31,2.49 -28.66,2.29 -29.02,2.10 -29.41,1.95 -29.81,1.82 -30.23,1.73 -30.67,1.66 -31.12,1.61 -31.60,1.60"/>
    </edge>
    <edge id=":rW_1" function="internal">
        <lane id=":rW_1_0" index="0" speed="8.33" length="13.48" shape="-25.66,6.65 -25.85,5.89 -26.02,5.16 -26.17,4.44 -26.30,3.73 -26.41,3.04 -26.50,2.35 -26.56,1.68 -26.61,1.00 -26.63,0.33 -26.63,-0.33 -26.61,-1.00 -26.56,-1.68 -26.50,-2.35 -26.41,-3.04 -26.30,-3.73 -26.17,-4.44 -26.02,-5.16 -25.85,-5.89 -25.66,-6.65"/>
    </edge>
    <edge id=":rW_2" function="internal">
        <lane id=":rW_2_0" index="0" speed="7.00" length="8.50" shape="-31.60,-1.60 -31.12,-1.61 -30.67,-1.66 -30.23,-1.73 -29.81,-1.82 -29.41,-1.95 -29.02,-2.10 -28.66,-2.29 -28.31,-2.49 -27.98,-2.73 -27.67,-3.00 -27.37,-3.29 -27.09,-3.61 -26.84,-3.96 -26.59,-4.34 -26.37,-4.75 -26.17,-5.18 -25.98,-5.64 -25.81,-6.13 -25.66,-6.65"/>
    </edge>

    <edge id="in_E" from="aE" to="rE" priority="-1">
        <lane id="in_E_0" index="0" speed="13.89" length="168.40" shape="200.00,1.60 31.60,1.60"/>
    </edge>
    <edge id="in_N" from="aN" to="rN" priority="-1">
        <lane id="in_N_0" index="0" speed="13.89" length="168.40" shape="-1.60,200.00 -1.60,31.60"/>
    </edge>
    <edge id="in_S" from="aS" to="rS" priority="-1">
        <lane id="in_S_0" index="0" speed="13.89" length="168.40" shape="1.60,-200.00 1.60,-31.60"/>
    </edge>
    <edge id="in_W" from="aW" to="rW" priority="-1">
        <lane id="in_W_0" index="0" speed="13.89" length="168.40" shape="-200.00,-1.60 -31.60,-1.60"/>
    </edge>
    <edge id="out_E" from="rE" to="aE" priority="-1">
        <lane id="out_E_0" index="0" speed="13.89" length="168.40" shape="31.60,-1.60 200.00,-1.60"/>
    </edge>
    <edge id="out_N" from="rN" to="aN" priority="-1">
        <lane id="out_N_0" index="0" speed="13.89" length="168.40" shape="1.60,31.60 1.60,200.00"/>
    </edge>
    <edge id="out_S" from="rS" to="aS" priority="-1">
        <lane id="out_S_0" index="0" speed="13.89" length="168.40" shape="-1.60,-31.60 -1.60,-200.00"/>
    </edge>
    <edge id="out_W" from="rW" to="aW" priority="-1">
        <lane id="out_W_0" index="0" speed="13.89" length="168.40" shape="-31.60,1.60 -200.00,1.60"/>
    </edge>
    <edge id="ring_rE_rN" from="rE" to="rN" priority="-1" shape="25.00,0.00 24.62,4.34 23.49,8.55 21.65,12.50 19.15,16.07 16.07,19.15 12.50,21.65 8.55,23.49 4.34,24.62 0.00,25.00">
        <lane id="ring_rE_rN_0" index="0" speed="8.33" length="28.26" shape="25.66,6.65 25.00,9.10 23.04,13.30 20.38,17.10 17.10,20.38 13.30,23.04 9.10,25.00 6.65,25.66"/>
    </edge>
    <edge id="ring_rN_rW" from="rN" to="rW" priority="-1" shape="0.00,25.00 -4.34,24.62 -8.55,23.49 -12.50,21.65 -16.07,19.15 -19.15,16.07 -21.65,12.50 -23.49,8.55 -24.62,4.34 -25.00,0.00">
        <lane id="ring_rN_rW_0" index="0" speed="8.33" length="28.26" shape="-6.65,25.66 -9.10,25.00 -13.30,23.04 -17.10,20.38 -20.38,17.10 -23.04,13.30 -25.00,9.10 -25.66,6.65"/>
    </edge>
    <edge id="ring_rS_rE" from="rS" to="rE" priority="-1" shape="0.00,-25.00 4.34,-24.62 8.55,-23.49 12.50,-21.65 16.07,-19.15 19.15,-16.07 21.65,-12.50 23.49,-8.55 24.62,-4.34 25.00,0.00">
        <lane id="ring_rS_rE_0" index="0" speed="8.33" length="28.26" shape="6.65,-25.66 9.10,-25.00 13.30,-23.04 17.10,-20.38 20.38,-17.10 23.04,-13.30 25.00,-9.10 25.66,-6.65"/>
    </edge>
    <edge id="ring_rW_rS" from="rW" to="rS" priority="-1" shape="-25.00,0.00 -24.62,-4.34 -23.49,-8.55 -21.65,-12.50 -19.15,-16.07 -16.07,-19.15 -12.50,-21.65 -8.55,-23.49 -4.34,-24.62 0.00,-25.00">
        <lane id="ring_rW_rS_0" index="0" speed="8.33" length="28.26" shape="-25.66,-6.65 -25.00,-9.10 -23.04,-13.30 -20.38,-17.10 -17.10,-20.38 -13.30,-23.04 -9.10,-25.00 -6.65,-25.66"/>
    </edge>

    <junction id="aE" type="dead_end" x="200.00" y="0.00" incLanes="out_E_0" intLanes="" shape="200.00,0.00 200.00,-3.20 200.00,0.00"/>
    <junction id="aN" type="dead_end" x="0.00" y="200.00" incLanes="out_N_0" intLanes="" shape="0.00,200.00 3.20,200.00 0.00,200.00"/>
    <junction id="aS" type="dead_end" x="0.00" y="-200.00" incLanes="out_S_0" intLanes="" shape="0.00,-200.00 -3.20,-200.00 0.00,-200.00"/>
    <junction id="aW" type="dead_end" x="-200.00" y="0.00" incLanes="out_W_0" intLanes="" shape="-200.00,0.00 -200.00,3.20 -200.00,0.00"/>
    <junction id="rE" type="priority" x="25.00" y="0.00" incLanes="in_E_0 ring_rS_rE_0" intLanes=":rE_0_0 :rE_1_0 :rE_2_0" shape="31.60,3.20 31.60,-3.20 29.62,-3.60 28.84,-4.10 28.18,-4.80 27.66,-5.69 27.28,-6.79 24.04,-6.50 24.74,-3.80 25.16,-1.74 25.30,0.00 25.16,1.74 24.74,3.80 24.04,6.50 27.28,6.79 28.18,4.80 28.84,4.10 29.62,3.60 30.54,3.30">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="rN" type="priority" x="0.00" y="25.00" incLanes="in_N_0 ring_rE_rN_0" intLanes=":rN_0_0 :rN_1_0 :rN_2_0" shape="-3.20,31.60 3.20,31.60 3.60,29.62 4.10,28.84 4.80,28.18 5.69,27.66 6.79,27.28 6.50,24.04 3.80,24.74 1.74,25.16 -0.00,25.30 -1.74,25.16 -3.80,24.74 -6.50,24.04 -6.79,27.28 -4.80,28.18 -4.10,28.84 -3.60,29.62 -3.30,30.54">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="rS" type="priority" x="0.00" y="-25.00" incLanes="in_S_0 ring_rW_rS_0" intLanes=":rS_0_0 :rS_1_0 :rS_2_0" shape="6.50,-24.04 6.79,-27.28 4.80,-28.18 4.10,-28.84 3.60,-29.62 3.30,-30.54 3.20,-31.60 -3.20,-31.60 -3.60,-29.62 -4.10,-28.84 -4.80,-28.18 -5.69,-27.66 -6.79,-27.28 -6.50,-24.04 -3.80,-24.74 -1.74,-25.16 0.00,-25.30 1.74,-25.16 3.80,-24.74">
        <request index="0" response="100" foes="100" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="001" cont="0"/>
    </junction>
    <junction id="rW" type="priority" x="-25.00" y="0.00" incLanes="ring_rN_rW_0 in_W_0" intLanes=":rW_0_0 :rW_1_0 :rW_2_0" shape="-27.28,6.79 -24.04,6.50 -24.74,3.80 -25.16,1.74 -25.30,-0.00 -25.16,-1.74 -24.74,-3.80 -24.04,-6.50 -27.28,-6.79 -28.18,-4.80 -28.84,-4.10 -29.62,-3.60 -30.54,-3.30 -31.60,-3.20 -31.60,3.20 -29.62,3.60 -28.84,4.10 -28.18,4.80 -27.66,5.69">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="100" cont="0"/>
        <request index="2" response="010" foes="010" cont="0"/>
    </junction>

    <connection from="in_E" to="ring_rE_rN" fromLane="0" toLane="0" via=":rE_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="in_N" to="ring_rN_rW" fromLane="0" toLane="0" via=":rN_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="in_S" to="ring_rS_rE" fromLane="0" toLane="0" via=":rS_0_0" dir="r" state="m" visibility="9.00"/>
    <connection from="in_W" to="ring_rW_rS" fromLane="0" toLane="0" via=":rW_2_0" dir="r" state="m" visibility="9.00"/>
    <connection from="ring_rE_rN" to="out_N" fromLane="0" toLane="0" via=":rN_1_0" dir="r" state="M"/>
    <connection from="ring_rE_rN" to="ring_rN_rW" fromLane="0" toLane="0" via=":rN_2_0" dir="s" state="M"/>
    <connection from="ring_rN_rW" to="out_W" fromLane="0" toLane="0" via=":rW_0_0" dir="r" state="M"/>
    <connection from="ring_rN_rW" to="ring_rW_rS" fromLane="0" toLane="0" via=":rW_1_0" dir="s" state="M"/>
    <connection from="ring_rS_rE" to="out_E" fromLane="0" toLane="0" via=":rE_1_0" dir="r" state="M"/>
    <connection from="ring_rS_rE" to="ring_rE_rN" fromLane="0" toLane="0" via=":rE_2_0" dir="s" state="M"/>
    <connection from="ring_rW_rS" to="out_S" fromLane="0" toLane="0" via=":rS_1_0" dir="r" state="M"/>
    <connection from="ring_rW_rS" to="ring_rS_rE" fromLane="0" toLane="0" via=":rS_2_0" dir="s" state="M"/>

    <connection from=":rE_0" to="ring_rE_rN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rE_1" to="out_E" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rE_2" to="ring_rE_rN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":rN_0" to="ring_rN_rW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rN_1" to="out_N" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rN_2" to="ring_rN_rW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":rS_0" to="ring_rS_rE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rS_1" to="out_S" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rS_2" to="ring_rS_rE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":rW_0" to="out_W" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":rW_1" to="ring_rW_rS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":rW_2" to="ring_rW_rS" fromLane="0" toLane="0" dir="r" state="M"/>

    <roundabout nodes="rE rN rS rW" edges="ring_rE_rN ring_rN_rW ring_rS_rE ring_rW_rS"/>

</net>
