<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-13 01:09:53 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="urban.nod.xml"/>
        <edge-files value="urban.edg.xml"/>
    </input>

    <output>
        <output-file value="urban.net.xml"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-100.00,-100.00,300.00,300.00" origBoundary="-100.00,-100.00,300.00,300.00" projParameter="!"/>

    <edge id=":n00_0" function="internal">
        <lane id=":n00_0_0" index="0" speed="6.08" length="7.74" shape="-1.60,3.20 -1.30,1.10 -0.40,-0.40 1.10,-1.30 3.20,-1.60"/>
    </edge>
    <edge id=":n00_1" function="internal">
        <lane id=":n00_1_0" index="0" speed="3.90" length="2.58" shape="3.20,1.60 2.50,1.70 2.00,2.00 1.70,2.50 1.60,3.20"/>
    </edge>
    <edge id=":n01_0" function="internal">
        <lane id=":n01_0_0" index="0" speed="6.51" length="9.03" shape="-1.60,107.20 -1.95,104.75 -3.00,103.00 -4.75,101.95 -7.20,101.60"/>
    </edge>
    <edge id=":n01_1" function="internal">
        <lane id=":n01_1_0" index="0" speed="13.89" length="14.40" shape="-1.60,107.20 -1.60,92.80"/>
    </edge>
    <edge id=":n01_2" function="internal">
        <lane id=":n01_2_0" index="0" speed="8.00" length="4.07" shape="-1.60,107.20 -1.05,103.35 -0.96,103.20"/>
    </edge>
    <edge id=":n01_12" function="internal">
        <lane id=":n01_12_0" index="0" speed="8.00" length="10.13" shape="-0.96,103.20 0.60,100.60 3.35,98.95 7.20,98.40"/>
    </edge>
    <edge id=":n01_3" function="internal">
        <lane id=":n01_3_0" index="0" speed="6.51" length="9.03" shape="7.20,101.60 4.75,101.95 3.00,103.00 1.95,104.75 1.60,107.20"/>
    </edge>
    <edge id=":n01_4" function="internal">
        <lane id=":n01_4_0" index="0" speed="13.89" length="14.40" shape="7.20,101.60 -7.20,101.60"/>
    </edge>
    <edge id=":n01_5" function="internal">
        <lane id=":n01_5_0" index="0" speed="8.00" length="14.19" shape="7.20,101.60 3.35,101.05 0.60,99.40 -1.05,96.65 -1.60,92.80"/>
    </edge>
    <edge id=":n01_6" function="internal">
        <lane id=":n01_6_0" index="0" speed="6.51" length="9.03" shape="1.60,92.80 1.95,95.25 3.00,97.00 4.75,98.05 7.20,98.40"/>
    </edge>
    <edge id=":n01_7" function="internal">
        <lane id=":n01_7_0" index="0" speed="13.89" length="14.40" shape="1.60,92.80 1.60,107.20"/>
    </edge>
    <edge id=":n01_8" function="internal">
        <lane id=":n01_8_0" index="0" speed="8.00" length="4.07" shape="1.60,92.80 1.05,96.65 0.96,96.80"/>
    </edge>
    <edge id=":n01_13" function="internal">
        <lane id=":n01_13_0" index="0" speed="8.00" length="10.13" shape="0.96,96.80 -0.60,99.40 -3.35,101.05 -7.20,101.60"/>
    </edge>
    <edge id=":n01_9" function="internal">
        <lane id=":n01_9_0" index="0" speed="6.51" length="9.03" shape="-7.20,98.40 -4.75,98.05 -3.00,97.00 -1.95,95.25 -1.60,92.80"/>
    </edge>
    <edge id=":n01_10" function="internal">
        <lane id=":n01_10_0" index="0" speed="13.89" length="14.40" shape="-7.20,98.40 7.20,98.40"/>
    </edge>
    <edge id=":n01_11" function="internal">
        <lane id=":n01_11_0" index="0" speed="8.00" length="14.19" shape="-7.20,98.40 -3.35,98.95 -0.60,100.60 1.05,103.35 1.60,107.20"/>
    </edge>
    <edge id=":n02_0" function="internal">
        <lane id=":n02_0_0" index="0" speed="6.08" length="7.74" shape="3.20,201.60 1.10,201.30 -0.40,200.40 -1.30,198.90 -1.60,196.80"/>
    </edge>
    <edge id=":n02_1" function="internal">
        <lane id=":n02_1_0" index="0" speed="3.90" length="2.58" shape="1.60,196.80 1.70,197.50 2.00,198.00 2.50,198.30 3.20,198.40"/>
    </edge>
    <edge id=":n10_0" function="internal">
        <lane id=":n10_0_0" index="0" speed="6.51" length="9.03" shape="98.40,7.20 98.05,4.75 97.00,3.00 95.25,1.95 92.80,1.60"/>
    </edge>
    <edge id=":n10_1" function="internal">
        <lane id=":n10_1_0" index="0" speed="13.89" length="14.40" shape="98.40,7.20 98.40,-7.20"/>
    </edge>
    <edge id=":n10_2" function="internal">
        <lane id=":n10_2_0" index="0" speed="8.00" length="4.07" shape="98.40,7.20 98.95,3.35 99.04,3.20"/>
    </edge>
    <edge id=":n10_12" function="internal">
        <lane id=":n10_12_0" index="0" speed="8.00" length="10.13" shape="99.04,3.20 100.60,0.60 103.35,-1.05 107.20,-1.60"/>
    </edge>
    <edge id=":n10_3" function="internal">
        <lane id=":n10_3_0" index="0" speed="6.51" length="9.03" shape="107.20,1.60 104.75,1.95 103.00,3.00 101.95,4.75 101.60,7.20"/>
    </edge>
    <edge id=":n10_4" function="internal">
        <lane id=":n10_4_0" index="0" speed="13.89" length="14.40" shape="107.20,1.60 92.80,1.60"/>
    </edge>
    <edge id=":n10_5" function="internal">
        <lane id=":n10_5_0" index="0" speed="8.00" length="14.19" shape="107.20,1.60 103.35,1.05 100.60,-0.60 98.95,-3.35 98.40,-7.20"/>
    </edge>
    <edge id=":n10_6" function="internal">
        <lane id=":n10_6_0" index="0" speed="6.51" length="9.03" shape="101.60,-7.20 101.95,-4.75 103.00,-3.00 104.75,-1.95 107.20,-1.60"/>
    </edge>
    <edge id=":n10_7" function="internal">
        <lane id=":n10_7_0" index="0" speed="13.89" length="14.40" shape="101.60,-7.20 101.60,7.20"/>
    </edge>
    <edge id=":n10_8" function="internal">
        <lane id=":n10_8_0" index="0" speed="8.00" length="4.07" shape="101.60,-7.20 101.05,-3.35 100.96,-3.20"/>
    </edge>
    <edge id=":n10_13" function="internal">
        <lane id=":n10_13_0" index="0" speed="8.00" length="10.13" shape="100.96,-3.20 99.40,-0.60 96.65,1.05 92.80,1.60"/>
    </edge>
    <edge id=":n10_9" function="internal">
        <lane id=":n10_9_0" index="0" speed="6.51" length="9.03" shape="92.80,-1.60 95.25,-1.95 97.00,-3.00 98.05,-4.75 98.40,-7.20"/>
    </edge>
    <edge id=":n10_10" function="internal">
        <lane id=":n10_10_0" index="0" speed="13.89" length="14.40" shape="92.80,-1.60 107.20,-1.60"/>
    </edge>
    <edge id=":n10_11" function="internal">
        <lane id=":n10_11_0" index="0" speed="8.00" length="14.19" shape="92.80,-1.60 96.65,-1.05 99.40,0.60 101.05,3.35 101.60,7.20"/>
    </edge>
    <edge id=":n11_0" function="internal">
        <lane id=":n11_0_0" index="0" speed="6.51" length="9.03" shape="98.40,107.20 98.05,104.75 97.00,103.00 95.25,101.95 92.80,101.60"/>
    </edge>
    <edge id=":n11_1" function="internal">
        <lane id=":n11_1_0" index="0" speed="13.89" length="14.40" shape="98.40,107.20 98.40,92.80"/>
    </edge>
    <edge id=":n11_2" function="internal">
        <lane id=":n11_2_0" index="0" speed="8.00" length="4.07" shape="98.40,107.20 98.95,103.35 99.04,103.20"/>
    </edge>
    <edge id=":n11_12" function="internal">
        <lane id=":n11_12_0" index="0" speed="8.00" length="10.13" shape="99.04,103.20 100.60,100.60 103.35,98.95 107.20,98.40"/>
    </edge>
    <edge id=":n11_3" function="internal">
        <lane id=":n11_3_0" index="0" speed="6.51" length="9.03" shape="107.20,101.60 104.75,101.95 103.00,103.00 101.95,104.75 101.60,107.20"/>
    </edge>
    <edge id=":n11_4" function="internal">
        <lane id=":n11_4_0" index="0" speed="13.89" length="14.40" shape="107.20,101.60 92.80,101.60"/>
    </edge>
    <edge id=":n11_5" function="internal">
        <lane id=":n11_5_0" index="0" speed="8.00" length="4.07" shape="107.20,101.60 103.35,101.05 103.20,100.96"/>
    </edge>
    <edge id=":n11_13" function="internal">
        <lane id=":n11_13_0" index="0" speed="8.00" length="10.13" shape="103.20,100.96 100.60,99.40 98.95,96.65 98.40,92.80"/>
    </edge>
    <edge id=":n11_6" function="internal">
        <lane id=":n11_6_0" index="0" speed="6.51" length="9.03" shape="101.60,92.80 101.95,95.25 103.00,97.00 104.75,98.05 107.20,98.40"/>
    </edge>
    <edge id=":n11_7" function="internal">
        <lane id=":n11_7_0" index="0" speed="13.89" length="14.40" shape="101.60,92.80 101.60,107.20"/>
    </edge>
    <edge id=":n11_8" function="internal">
        <lane id=":n11_8_0" index="0" speed="8.00" length="4.07" shape="101.60,92.80 101.05,96.65 100.96,96.80"/>
    </edge>
    <edge id=":n11_14" function="internal">
        <lane id=":n11_14_0" index="0" speed="8.00" length="10.13" shape="100.96,96.80 99.40,99.40 96.65,101.05 92.80,101.60"/>
    </edge>
    <edge id=":n11_9" function="internal">
        <lane id=":n11_9_0" index="0" speed="6.51" length="9.03" shape="92.80,98.40 95.25,98.05 97.00,97.00 98.05,95.25 98.40,92.80"/>
    </edge>
    <edge id=":n11_10" function="internal">
        <lane id=":n11_10_0" index="0" speed="13.89" length="14.40" shape="92.80,98.40 107.20,98.40"/>
    </edge>
    <edge id=":n11_11" function="internal">
        <lane id=":n11_11_0" index="0" speed="8.00" length="4.07" shape="92.80,98.40 96.65,98.95 96.80,99.04"/>
    </edge>
    <edge id=":n11_15" function="internal">
        <lane id=":n11_15_0" index="0" speed="8.00" length="10.13" shape="96.80,99.04 99.40,100.60 101.05,103.35 101.60,107.20"/>
    </edge>
    <edge id=":n12_0" function="internal">
        <lane id=":n12_0_0" index="0" speed="6.51" length="9.03" shape="98.40,207.20 98.05,204.75 97.00,203.00 95.25,201.95 92.80,201.60"/>
    </edge>
    <edge id=":n12_1" function="internal">
        <lane id=":n12_1_0" index="0" speed="13.89" length="14.40" shape="98.40,207.20 98.40,192.80"/>
    </edge>
    <edge id=":n12_2" function="internal">
        <lane id=":n12_2_0" index="0" speed="8.00" length="4.07" shape="98.40,207.20 98.95,203.35 99.04,203.20"/>
    </edge>
    <edge id=":n12_12" function="internal">
        <lane id=":n12_12_0" index="0" speed="8.00" length="10.13" shape="99.04,203.20 100.60,200.60 103.35,198.95 107.20,198.40"/>
    </edge>
    <edge id=":n12_3" function="internal">
        <lane id=":n12_3_0" index="0" speed="6.51" length="9.03" shape="107.20,201.60 104.75,201.95 103.00,203.00 101.95,204.75 101.60,207.20"/>
    </edge>
    <edge id=":n12_4" function="internal">
        <lane id=":n12_4_0" index="0" speed="13.89" length="14.40" shape="107.20,201.60 92.80,201.60"/>
    </edge>
    <edge id=":n12_5" function="internal">
        <lane id=":n12_5_0" index="0" speed="8.00" length="14.19" shape="107.20,201.60 103.35,201.05 100.60,199.40 98.95,196.65 98.40,192.80"/>
    </edge>
    <edge id=":n12_6" function="internal">
        <lane id=":n12_6_0" index="0" speed="6.51" length="9.03" shape="101.60,192.80 101.95,195.25 103.00,197.00 104.75,198.05 107.20,198.40"/>
    </edge>
    <edge id=":n12_7" function="internal">
        <lane id=":n12_7_0" index="0" speed="13.89" length="14.40" shape="101.60,192.80 101.60,207.20"/>
    </edge>
    <edge id=":n12_8" function="internal">
        <lane id=":n12_8_0" index="0" speed="8.00" length="4.07" shape="101.60,192.80 101.05,196.65 100.96,196.80"/>
    </edge>
    <edge id=":n12_13" function="internal">
        <lane id=":n12_13_0" index="0" speed="8.00" length="10.13" shape="100.96,196.80 99.40,199.40 96.65,201.05 92.80,201.60"/>
    </edge>
    <edge id=":n12_9" function="internal">
        <lane id=":n12_9_0" index="0" speed="6.51" length="9.03" shape="92.80,198.40 95.25,198.05 97.00,197.00 98.05,195.25 98.40,192.80"/>
    </edge>
    <edge id=":n12_10" function="internal">
        <lane id=":n12_10_0" index="0" speed="13.89" length="14.40" shape="92.80,198.40 107.20,198.40"/>
    </edge>
    <edge id=":n12_11" function="internal">
        <lane id=":n12_11_0" index="0" speed="8.00" length="14.19" shape="92.80,198.40 96.65,198.95 99.40,200.60 101.05,203.35 101.60,207.20"/>
    </edge>
    <edge id=":n20_0" function="internal">
        <lane id=":n20_0_0" index="0" speed="3.90" length="2.58" shape="198.40,3.20 198.30,2.50 198.00,2.00 197.50,1.70 196.80,1.60"/>
    </edge>
    <edge id=":n20_1" function="internal">
        <lane id=":n20_1_0" index="0" speed="6.08" length="7.74" shape="196.80,-1.60 198.90,-1.30 200.40,-0.40 201.30,1.10 201.60,3.20"/>
    </edge>
    <edge id=":n21_0" function="internal">
        <lane id=":n21_0_0" index="0" speed="6.51" length="9.03" shape="198.40,107.20 198.05,104.75 197.00,103.00 195.25,101.95 192.80,101.60"/>
    </edge>
    <edge id=":n21_1" function="internal">
        <lane id=":n21_1_0" index="0" speed="13.89" length="14.40" shape="198.40,107.20 198.40,92.80"/>
    </edge>
    <edge id=":n21_2" function="internal">
        <lane id=":n21_2_0" index="0" speed="8.00" length="4.07" shape="198.40,107.20 198.95,103.35 199.04,103.20"/>
    </edge>
    <edge id=":n21_12" function="internal">
        <lane id=":n21_12_0" index="0" speed="8.00" length="10.13" shape="199.04,103.20 200.60,100.60 203.35,98.95 207.20,98.40"/>
    </edge>
    <edge id=":n21_3" function="internal">
        <lane id=":n21_3_0" index="0" speed="6.51" length="9.03" shape="207.20,101.60 204.75,101.95 203.00,103.00 201.95,104.75 201.60,107.20"/>
    </edge>
    <edge id=":n21_4" function="internal">
        <lane id=":n21_4_0" index="0" speed="13.89" length="14.40" shape="207.20,101.60 192.80,101.60"/>
    </edge>
    <edge id=":n21_5" function="internal">
        <lane id=":n21_5_0" index="0" speed="8.00" length="14.19" shape="207.20,101.60 203.35,101.05 200.60,99.40 198.95,96.65 198.40,92.80"/>
    </edge>
    <edge id=":n21_6" function="internal">
        <lane id=":n21_6_0" index="0" speed="6.51" length="9.03" shape="201.60,92.80 201.95,95.25 203.00,97.00 204.75,98.05 207.20,98.40"/>
    </edge>
    <edge id=":n21_7" function="internal">
        <lane id=":n21_7_0" index="0" speed="13.89" length="14.40" shape="201.60,92.80 201.60,107.20"/>
    </edge>
    <edge id=":n21_8" function="internal">
        <lane id=":n21_8_0" index="0" speed="8.00" length="4.07" shape="201.60,92.80 201.05,96.65 200.96,96.80"/>
    </edge>
    <edge id=":n21_13" function="internal">
        <lane id=":n21_13_0" index="0" speed="8.00" length="10.13" shape="200.96,96.80 199.40,99.40 196.65,101.05 192.80,101.60"/>
    </edge>
    <edge id=":n21_9" function="internal">
        <lane id=":n21_9_0" index="0" speed="6.51" length="9.03" shape="192.80,98.40 195.25,98.05 197.00,97.00 198.05,95.25 198.40,92.80"/>
    </edge>
    <edge id=":n21_10" function="internal">
        <lane id=":n21_10_0" index="0" speed="13.89" length="14.40" shape="192.80,98.40 207.20,98.40"/>
    </edge>
    <edge id=":n21_11" function="internal">
        <lane id=":n21_11_0" index="0" speed="8.00" length="14.19" shape="192.80,98.40 196.65,98.95 199.40,100.60 201.05,103.35 201.60,107.20"/>
    </edge>
    <edge id=":n22_0" function="internal">
        <lane id=":n22_0_0" index="0" speed="6.08" length="7.74" shape="201.60,196.80 201.30,198.90 200.40,200.40 198.90,201.30 196.80,201.60"/>
    </edge>
    <edge id=":n22_1" function="internal">
        <lane id=":n22_1_0" index="0" speed="3.90" length="2.58" shape="196.80,198.40 197.50,198.30 198.00,198.00 198.30,197.50 198.40,196.80"/>
    </edge>

    <edge id="e1_n21" from="e1" to="n21" priority="-1">
        <lane id="e1_n21_0" index="0" speed="13.89" length="92.80" shape="300.00,101.60 207.20,101.60"/>
    </edge>
    <edge id="n00_n01" from="n00" to="n01" priority="-1">
        <lane id="n00_n01_0" index="0" speed="13.89" length="89.60" shape="1.60,3.20 1.60,92.80"/>
    </edge>
    <edge id="n00_n10" from="n00" to="n10" priority="-1">
        <lane id="n00_n10_0" index="0" speed="13.89" length="89.60" shape="3.20,-1.60 92.80,-1.60"/>
    </edge>
    <edge id="n01_n00" from="n01" to="n00" priority="-1">
        <lane id="n01_n00_0" index="0" speed="13.89" length="89.60" shape="-1.60,92.80 -1.60,3.20"/>
    </edge>
    <edge id="n01_n02" from="n01" to="n02" priority="-1">
        <lane id="n01_n02_0" index="0" speed="13.89" length="89.60" shape="1.60,107.20 1.60,196.80"/>
    </edge>
    <edge id="n01_n11" from="n01" to="n11" priority="-1">
        <lane id="n01_n11_0" index="0" speed="13.89" length="85.60" shape="7.20,98.40 92.80,98.40"/>
    </edge>
    <edge id="n01_w1" from="n01" to="w1" priority="-1">
        <lane id="n01_w1_0" index="0" speed="13.89" length="92.80" shape="-7.20,101.60 -100.00,101.60"/>
    </edge>
    <edge id="n02_n01" from="n02" to="n01" priority="-1">
        <lane id="n02_n01_0" index="0" speed="13.89" length="89.60" shape="-1.60,196.80 -1.60,107.20"/>
    </edge>
    <edge id="n02_n12" from="n02" to="n12" priority="-1">
        <lane id="n02_n12_0" index="0" speed="13.89" length="89.60" shape="3.20,198.40 92.80,198.40"/>
    </edge>
    <edge id="n10_n00" from="n10" to="n00" priority="-1">
        <lane id="n10_n00_0" index="0" speed="13.89" length="89.60" shape="92.80,1.60 3.20,1.60"/>
    </edge>
    <edge id="n10_n11" from="n10" to="n11" priority="-1">
        <lane id="n10_n11_0" index="0" speed="13.89" length="85.60" shape="101.60,7.20 101.60,92.80"/>
    </edge>
    <edge id="n10_n20" from="n10" to="n20" priority="-1">
        <lane id="n10_n20_0" index="0" speed="13.89" length="89.60" shape="107.20,-1.60 196.80,-1.60"/>
    </edge>
    <edge id="n10_s1" from="n10" to="s1" priority="-1">
        <lane id="n10_s1_0" index="0" speed="13.89" length="92.80" shape="98.40,-7.20 98.40,-100.00"/>
    </edge>
    <edge id="n11_n01" from="n11" to="n01" priority="-1">
        <lane id="n11_n01_0" index="0" speed="13.89" length="85.60" shape="92.80,101.60 7.20,101.60"/>
    </edge>
    <edge id="n11_n10" from="n11" to="n10" priority="-1">
        <lane id="n11_n10_0" index="0" speed="13.89" length="85.60" shape="98.40,92.80 98.40,7.20"/>
    </edge>
    <edge id="n11_n12" from="n11" to="n12" priority="-1">
        <lane id="n11_n12_0" index="0" speed="13.89" length="85.60" shape="101.60,107.20 101.60,192.80"/>
    </edge>
    <edge id="n11_n21" from="n11" to="n21" priority="-1">
        <lane id="n11_n21_0" index="0" speed="13.89" length="85.60" shape="107.20,98.40 192.80,98.40"/>
    </edge>
    <edge id="n12_n02" from="n12" to="n02" priority="-1">
        <lane id="n12_n02_0" index="0" speed="13.89" length="89.60" shape="92.80,201.60 3.20,201.60"/>
    </edge>
    <edge id="n12_n1" from="n12" to="n1" priority="-1">
        <lane id="n12_n1_0" index="0" speed="13.89" length="92.80" shape="101.60,207.20 101.60,300.00"/>
    </edge>
    <edge id="n12_n11" from="n12" to="n11" priority="-1">
        <lane id="n12_n11_0" index="0" speed="13.89" length="85.60" shape="98.40,192.80 98.40,107.20"/>
    </edge>
    <edge id="n12_n22" from="n12" to="n22" priority="-1">
        <lane id="n12_n22_0" index="0" speed="13.89" length="89.60" shape="107.20,198.40 196.80,198.40"/>
    </edge>
    <edge id="n1_n12" from="n1" to="n12" priority="-1">
        <lane id="n1_n12_0" index="0" speed="13.89" length="92.80" shape="98.40,300.00 98.40,207.20"/>
    </edge>
    <edge id="n20_n10" from="n20" to="n10" priority="-1">
        <lane id="n20_n10_0" index="0" speed="13.89" length="89.60" shape="196.80,1.60 107.20,1.60"/>
    </edge>
    <edge id="n20_n21" from="n20" to="n21" priority="-1">
        <lane id="n20_n21_0" index="0" speed="13.89" length="89.60" shape="201.60,3.20 201.60,92.80"/>
    </edge>
    <edge id="n21_e1" from="n21" to="e1" priority="-1">
        <lane id="n21_e1_0" index="0" speed="13.89" length="92.80" shape="207.20,98.40 300.00,98.40"/>
    </edge>
    <edge id="n21_n11" from="n21" to="n11" priority="-1">
        <lane id="n21_n11_0" index="0" speed="13.89" length="85.60" shape="192.80,101.60 107.20,101.60"/>
    </edge>
    <edge id="n21_n20" from="n21" to="n20" priority="-1">
        <lane id="n21_n20_0" index="0" speed="13.89" length="89.60" shape="198.40,92.80 198.40,3.20"/>
    </edge>
    <edge id="n21_n22" from="n21" to="n22" priority="-1">
        <lane id="n21_n22_0" index="0" speed="13.89" length="89.60" shape="201.60,107.20 201.60,196.80"/>
    </edge>
    <edge id="n22_n12" from="n22" to="n12" priority="-1">
        <lane id="n22_n12_0" index="0" speed="13.89" length="89.60" shape="196.80,201.60 107.20,201.60"/>
    </edge>
    <edge id="n22_n21" from="n22" to="n21" priority="-1">
        <lane id="n22_n21_0" index="0" speed="13.89" length="89.60" shape="198.40,196.80 198.40,107.20"/>
    </edge>
    <edge id="s1_n10" from="s1" to="n10" priority="-1">
        <lane id="s1_n10_0" index="0" speed="13.89" length="92.80" shape="101.60,-100.00 101.60,-7.20"/>
    </edge>
    <edge id="w1_n01" from="w1" to="n01" priority="-1">
        <lane id="w1_n01_0" index="0" speed="13.89" length="92.80" shape="-100.00,98.40 -7.20,98.40"/>
    </edge>

    <tlLogic id="n11" type="static" programID="0" offset="0">
        <phase duration="42" state="GGgrrrGGgrrr"/>
        <phase duration="3"  state="yyyrrryyyrrr"/>
        <phase duration="42" state="rrrGGgrrrGGg"/>
        <phase duration="3"  state="rrryyyrrryyy"/>
    </tlLogic>

    <junction id="e1" type="dead_end" x="300.00" y="100.00" incLanes="n21_e1_0" intLanes="" shape="300.00,100.00 300.00,96.80 300.00,100.00"/>
    <junction id="n00" type="priority" x="0.00" y="0.00" incLanes="n01_n00_0 n10_n00_0" intLanes=":n00_0_0 :n00_1_0" shape="-3.20,3.20 3.20,3.20 3.20,-3.20 -0.36,-2.49 -1.60,-1.60 -2.49,-0.36 -3.02,1.24">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="n01" type="priority" x="0.00" y="100.00" incLanes="n02_n01_0 n11_n01_0 n00_n01_0 w1_n01_0" intLanes=":n01_0_0 :n01_1_0 :n01_12_0 :n01_3_0 :n01_4_0 :n01_5_0 :n01_6_0 :n01_7_0 :n01_13_0 :n01_9_0 :n01_10_0 :n01_11_0" shape="-3.20,107.20 3.20,107.20 3.64,104.98 4.20,104.20 4.98,103.64 5.98,103.31 7.20,103.20 7.20,96.80 4.98,96.36 4.20,95.80 3.64,95.02 3.31,94.02 3.20,92.80 -3.20,92.80 -3.64,95.02 -4.20,95.80 -4.98,96.36 -5.98,96.69 -7.20,96.80 -7.20,103.20 -4.98,103.64 -4.20,104.20 -3.64,104.98 -3.31,105.98">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000011000000" foes="110111110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="111110000110" foes="111110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000111" foes="110000110111" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110011110" foes="000110111110" cont="0"/>
    </junction>
    <junction id="n02" type="priority" x="0.00" y="200.00" incLanes="n12_n02_0 n01_n02_0" intLanes=":n02_0_0 :n02_1_0" shape="3.20,203.20 3.20,196.80 -3.20,196.80 -2.49,200.36 -1.60,201.60 -0.36,202.49 1.24,203.02">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="n1" type="dead_end" x="100.00" y="300.00" incLanes="n12_n1_0" intLanes="" shape="100.00,300.00 103.20,300.00 100.00,300.00"/>
    <junction id="n10" type="priority" x="100.00" y="0.00" incLanes="n11_n10_0 n20_n10_0 s1_n10_0 n00_n10_0" intLanes=":n10_0_0 :n10_1_0 :n10_12_0 :n10_3_0 :n10_4_0 :n10_5_0 :n10_6_0 :n10_7_0 :n10_13_0 :n10_9_0 :n10_10_0 :n10_11_0" shape="96.80,7.20 103.20,7.20 103.64,4.98 104.20,4.20 104.98,3.64 105.98,3.31 107.20,3.20 107.20,-3.20 104.98,-3.64 104.20,-4.20 103.64,-4.98 103.31,-5.98 103.20,-7.20 96.80,-7.20 96.36,-4.98 95.80,-4.20 95.02,-3.64 94.02,-3.31 92.80,-3.20 92.80,3.20 95.02,3.64 95.80,4.20 96.36,4.98 96.69,5.98">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000111000000" foes="110111110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="111110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000011" foes="110000110111" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110111110" foes="000110111110" cont="0"/>
    </junction>
    <junction id="n11" type="traffic_light" x="100.00" y="100.00" incLanes="n12_n11_0 n21_n11_0 n10_n11_0 n01_n11_0" intLanes=":n11_0_0 :n11_1_0 :n11_12_0 :n11_3_0 :n11_4_0 :n11_13_0 :n11_6_0 :n11_7_0 :n11_14_0 :n11_9_0 :n11_10_0 :n11_15_0" shape="96.80,107.20 103.20,107.20 103.64,104.98 104.20,104.20 104.98,103.64 105.98,103.31 107.20,103.20 107.20,96.80 104.98,96.36 104.20,95.80 103.64,95.02 103.31,94.02 103.20,92.80 96.80,92.80 96.36,95.02 95.80,95.80 95.02,96.36 94.02,96.69 92.80,96.80 92.80,103.20 95.02,103.64 95.80,104.20 96.36,104.98 96.69,105.98">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="100000100000" foes="111100110000" cont="0"/>
        <request index="2"  response="100011100000" foes="110111110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="111110000110" cont="1"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="100000100000" foes="110000111100" cont="0"/>
        <request index="8"  response="100000100111" foes="110000110111" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110111110" foes="000110111110" cont="1"/>
    </junction>
    <junction id="n12" type="priority" x="100.00" y="200.00" incLanes="n1_n12_0 n22_n12_0 n11_n12_0 n02_n12_0" intLanes=":n12_0_0 :n12_1_0 :n12_12_0 :n12_3_0 :n12_4_0 :n12_5_0 :n12_6_0 :n12_7_0 :n12_13_0 :n12_9_0 :n12_10_0 :n12_11_0" shape="96.80,207.20 103.20,207.20 103.64,204.98 104.20,204.20 104.98,203.64 105.98,203.31 107.20,203.20 107.20,196.80 104.98,196.36 104.20,195.80 103.64,195.02 103.31,194.02 103.20,192.80 96.80,192.80 96.36,195.02 95.80,195.80 95.02,196.36 94.02,196.69 92.80,196.80 92.80,203.20 95.02,203.64 95.80,204.20 96.36,204.98 96.69,205.98">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000011000000" foes="110111110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="011110000110" foes="111110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000111" foes="110000110111" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110111110" foes="000110111110" cont="0"/>
    </junction>
    <junction id="n20" type="priority" x="200.00" y="0.00" incLanes="n21_n20_0 n10_n20_0" intLanes=":n20_0_0 :n20_1_0" shape="196.80,3.20 203.20,3.20 202.49,-0.36 201.60,-1.60 200.36,-2.49 198.76,-3.02 196.80,-3.20">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="n21" type="priority" x="200.00" y="100.00" incLanes="n22_n21_0 e1_n21_0 n20_n21_0 n11_n21_0" intLanes=":n21_0_0 :n21_1_0 :n21_12_0 :n21_3_0 :n21_4_0 :n21_5_0 :n21_6_0 :n21_7_0 :n21_13_0 :n21_9_0 :n21_10_0 :n21_11_0" shape="196.80,107.20 203.20,107.20 203.64,104.98 204.20,104.20 204.98,103.64 205.98,103.31 207.20,103.20 207.20,96.80 204.98,96.36 204.20,95.80 203.64,95.02 203.31,94.02 203.20,92.80 196.80,92.80 196.36,95.02 195.80,95.80 195.02,96.36 194.02,96.69 192.80,96.80 192.80,103.20 195.02,103.64 195.80,104.20 196.36,104.98 196.69,105.98">
        <request index="0"  response="000000000000" foes="000100010000" cont="0"/>
        <request index="1"  response="000000000000" foes="111100110000" cont="0"/>
        <request index="2"  response="000011000000" foes="110111110000" cont="1"/>
        <request index="3"  response="000010000000" foes="100010000000" cont="0"/>
        <request index="4"  response="000110000111" foes="100110000111" cont="0"/>
        <request index="5"  response="111110000110" foes="111110000110" cont="0"/>
        <request index="6"  response="000000000000" foes="010000000100" cont="0"/>
        <request index="7"  response="000000000000" foes="110000111100" cont="0"/>
        <request index="8"  response="000000000111" foes="110000110111" cont="1"/>
        <request index="9"  response="000000000010" foes="000000100010" cont="0"/>
        <request index="10" response="000111000110" foes="000111100110" cont="0"/>
        <request index="11" response="000110011110" foes="000110111110" cont="0"/>
    </junction>
    <junction id="n22" type="priority" x="200.00" y="200.00" incLanes="n21_n22_0 n12_n22_0" intLanes=":n22_0_0 :n22_1_0" shape="203.20,196.80 196.80,196.80 196.80,203.20 200.36,202.49 201.60,201.60 202.49,200.36 203.02,198.76">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="s1" type="dead_end" x="100.00" y="-100.00" incLanes="n10_s1_0" intLanes="" shape="100.00,-100.00 96.80,-100.00 100.00,-100.00"/>
    <junction id="w1" type="dead_end" x="-100.00" y="100.00" incLanes="n01_w1_0" intLanes="" shape="-100.00,100.00 -100.00,103.20 -100.00,100.00"/>

    <junction id=":n01_12_0" type="internal" x="-0.96" y="103.20" incLanes=":n01_2_0 n00_n01_0" intLanes=":n01_4_0 :n01_5_0 :n01_6_0 :n01_7_0 :n01_10_0 :n01_11_0"/>
    <junction id=":n01_13_0" type="internal" x="0.96" y="96.80" incLanes=":n01_8_0 n02_n01_0" intLanes=":n01_0_0 :n01_1_0 :n01_4_0 :n01_5_0 :n01_10_0 :n01_11_0"/>
    <junction id=":n10_12_0" type="internal" x="99.04" y="3.20" incLanes=":n10_2_0 s1_n10_0" intLanes=":n10_4_0 :n10_5_0 :n10_6_0 :n10_7_0 :n10_10_0 :n10_11_0"/>
    <junction id=":n10_13_0" type="internal" x="100.96" y="-3.20" incLanes=":n10_8_0 n11_n10_0" intLanes=":n10_0_0 :n10_1_0 :n10_4_0 :n10_5_0 :n10_10_0 :n10_11_0"/>
    <junction id=":n11_12_0" type="internal" x="99.04" y="103.20" incLanes=":n11_2_0 n10_n11_0" intLanes=":n11_4_0 :n11_5_0 :n11_6_0 :n11_7_0 :n11_10_0 :n11_11_0"/>
    <junction id=":n11_13_0" type="internal" x="103.20" y="100.96" incLanes=":n11_5_0 n01_n11_0" intLanes=":n11_1_0 :n11_2_0 :n11_7_0 :n11_8_0 :n11_9_0 :n11_10_0"/>
    <junction id=":n11_14_0" type="internal" x="100.96" y="96.80" incLanes=":n11_8_0 n12_n11_0" intLanes=":n11_0_0 :n11_1_0 :n11_4_0 :n11_5_0 :n11_10_0 :n11_11_0"/>
    <junction id=":n11_15_0" type="internal" x="96.80" y="99.04" incLanes=":n11_11_0 n21_n11_0" intLanes=":n11_1_0 :n11_2_0 :n11_3_0 :n11_4_0 :n11_7_0 :n11_8_0"/>
    <junction id=":n12_12_0" type="internal" x="99.04" y="203.20" incLanes=":n12_2_0 n11_n12_0" intLanes=":n12_4_0 :n12_5_0 :n12_6_0 :n12_7_0 :n12_10_0 :n12_11_0"/>
    <junction id=":n12_13_0" type="internal" x="100.96" y="196.80" incLanes=":n12_8_0 n1_n12_0" intLanes=":n12_0_0 :n12_1_0 :n12_4_0 :n12_5_0 :n12_10_0 :n12_11_0"/>
    <junction id=":n21_12_0" type="internal" x="199.04" y="103.20" incLanes=":n21_2_0 n20_n21_0" intLanes=":n21_4_0 :n21_5_0 :n21_6_0 :n21_7_0 :n21_10_0 :n21_11_0"/>
    <junction id=":n21_13_0" type="internal" x="200.96" y="96.80" incLanes=":n21_8_0 n22_n21_0" intLanes=":n21_0_0 :n21_1_0 :n21_4_0 :n21_5_0 :n21_10_0 :n21_11_0"/>

    <connection from="e1_n21" to="n21_n22" fromLane="0" toLane="0" via=":n21_3_0" dir="r" state="m"/>
    <connection from="e1_n21" to="n21_n11" fromLane="0" toLane="0" via=":n21_4_0" dir="s" state="m"/>
    <connection from="e1_n21" to="n21_n20" fromLane="0" toLane="0" via=":n21_5_0" dir="l" state="m"/>
    <connection from="n00_n01" to="n01_n11" fromLane="0" toLane="0" via=":n01_6_0" dir="r" state="M"/>
    <connection from="n00_n01" to="n01_n02" fromLane="0" toLane="0" via=":n01_7_0" dir="s" state="M"/>
    <connection from="n00_n01" to="n01_w1" fromLane="0" toLane="0" via=":n01_8_0" dir="l" state="m"/>
    <connection from="n00_n10" to="n10_s1" fromLane="0" toLane="0" via=":n10_9_0" dir="r" state="m"/>
    <connection from="n00_n10" to="n10_n20" fromLane="0" toLane="0" via=":n10_10_0" dir="s" state="m"/>
    <connection from="n00_n10" to="n10_n11" fromLane="0" toLane="0" via=":n10_11_0" dir="l" state="m"/>
    <connection from="n01_n00" to="n00_n10" fromLane="0" toLane="0" via=":n00_0_0" dir="l" state="M"/>
    <connection from="n01_n02" to="n02_n12" fromLane="0" toLane="0" via=":n02_1_0" dir="r" state="M"/>
    <connection from="n01_n11" to="n11_n10" fromLane="0" toLane="0" via=":n11_9_0" tl="n11" linkIndex="9" dir="r" state="o"/>
    <connection from="n01_n11" to="n11_n21" fromLane="0" toLane="0" via=":n11_10_0" tl="n11" linkIndex="10" dir="s" state="o"/>
    <connection from="n01_n11" to="n11_n12" fromLane="0" toLane="0" via=":n11_11_0" tl="n11" linkIndex="11" dir="l" state="o"/>
    <connection from="n02_n01" to="n01_w1" fromLane="0" toLane="0" via=":n01_0_0" dir="r" state="M"/>
    <connection from="n02_n01" to="n01_n00" fromLane="0" toLane="0" via=":n01_1_0" dir="s" state="M"/>
    <connection from="n02_n01" to="n01_n11" fromLane="0" toLane="0" via=":n01_2_0" dir="l" state="m"/>
    <connection from="n02_n12" to="n12_n11" fromLane="0" toLane="0" via=":n12_9_0" dir="r" state="m"/>
    <connection from="n02_n12" to="n12_n22" fromLane="0" toLane="0" via=":n12_10_0" dir="s" state="m"/>
    <connection from="n02_n12" to="n12_n1" fromLane="0" toLane="0" via=":n12_11_0" dir="l" state="m"/>
    <connection from="n10_n00" to="n00_n01" fromLane="0" toLane="0" via=":n00_1_0" dir="r" state="M"/>
    <connection from="n10_n11" to="n11_n21" fromLane="0" toLane="0" via=":n11_6_0" tl="n11" linkIndex="6" dir="r" state="O"/>
    <connection from="n10_n11" to="n11_n12" fromLane="0" toLane="0" via=":n11_7_0" tl="n11" linkIndex="7" dir="s" state="O"/>
    <connection from="n10_n11" to="n11_n01" fromLane="0" toLane="0" via=":n11_8_0" tl="n11" linkIndex="8" dir="l" state="o"/>
    <connection from="n10_n20" to="n20_n21" fromLane="0" toLane="0" via=":n20_1_0" dir="l" state="M"/>
    <connection from="n11_n01" to="n01_n02" fromLane="0" toLane="0" via=":n01_3_0" dir="r" state="m"/>
    <connection from="n11_n01" to="n01_w1" fromLane="0" toLane="0" via=":n01_4_0" dir="s" state="m"/>
    <connection from="n11_n01" to="n01_n00" fromLane="0" toLane="0" via=":n01_5_0" dir="l" state="m"/>
    <connection from="n11_n10" to="n10_n00" fromLane="0" toLane="0" via=":n10_0_0" dir="r" state="M"/>
    <connection from="n11_n10" to="n10_s1" fromLane="0" toLane="0" via=":n10_1_0" dir="s" state="M"/>
    <connection from="n11_n10" to="n10_n20" fromLane="0" toLane="0" via=":n10_2_0" dir="l" state="m"/>
    <connection from="n11_n12" to="n12_n22" fromLane="0" toLane="0" via=":n12_6_0" dir="r" state="M"/>
    <connection from="n11_n12" to="n12_n1" fromLane="0" toLane="0" via=":n12_7_0" dir="s" state="M"/>
    <connection from="n11_n12" to="n12_n02" fromLane="0" toLane="0" via=":n12_8_0" dir="l" state="m"/>
    <connection from="n11_n21" to="n21_n20" fromLane="0" toLane="0" via=":n21_9_0" dir="r" state="m"/>
    <connection from="n11_n21" to="n21_e1" fromLane="0" toLane="0" via=":n21_10_0" dir="s" state="m"/>
    <connection from="n11_n21" to="n21_n22" fromLane="0" toLane="0" via=":n21_11_0" dir="l" state="m"/>
    <connection from="n12_n02" to="n02_n01" fromLane="0" toLane="0" via=":n02_0_0" dir="l" state="M"/>
    <connection from="n12_n11" to="n11_n01" fromLane="0" toLane="0" via=":n11_0_0" tl="n11" linkIndex="0" dir="r" state="O"/>
    <connection from="n12_n11" to="n11_n10" fromLane="0" toLane="0" via=":n11_1_0" tl="n11" linkIndex="1" dir="s" state="O"/>
    <connection from="n12_n11" to="n11_n21" fromLane="0" toLane="0" via=":n11_2_0" tl="n11" linkIndex="2" dir="l" state="o"/>
    <connection from="n12_n22" to="n22_n21" fromLane="0" toLane="0" via=":n22_1_0" dir="r" state="M"/>
    <connection from="n1_n12" to="n12_n02" fromLane="0" toLane="0" via=":n12_0_0" dir="r" state="M"/>
    <connection from="n1_n12" to="n12_n11" fromLane="0" toLane="0" via=":n12_1_0" dir="s" state="M"/>
    <connection from="n1_n12" to="n12_n22" fromLane="0" toLane="0" via=":n12_2_0" dir="l" state="m"/>
    <connection from="n20_n10" to="n10_n11" fromLane="0" toLane="0" via=":n10_3_0" dir="r" state="m"/>
    <connection from="n20_n10" to="n10_n00" fromLane="0" toLane="0" via=":n10_4_0" dir="s" state="m"/>
    <connection from="n20_n10" to="n10_s1" fromLane="0" toLane="0" via=":n10_5_0" dir="l" state="m"/>
    <connection from="n20_n21" to="n21_e1" fromLane="0" toLane="0" via=":n21_6_0" dir="r" state="M"/>
    <connection from="n20_n21" to="n21_n22" fromLane="0" toLane="0" via=":n21_7_0" dir="s" state="M"/>
    <connection from="n20_n21" to="n21_n11" fromLane="0" toLane="0" via=":n21_8_0" dir="l" state="m"/>
    <connection from="n21_n11" to="n11_n12" fromLane="0" toLane="0" via=":n11_3_0" tl="n11" linkIndex="3" dir="r" state="o"/>
    <connection from="n21_n11" to="n11_n01" fromLane="0" toLane="0" via=":n11_4_0" tl="n11" linkIndex="4" dir="s" state="o"/>
    <connection from="n21_n11" to="n11_n10" fromLane="0" toLane="0" via=":n11_5_0" tl="n11" linkIndex="5" dir="l" state="o"/>
    <connection from="n21_n20" to="n20_n10" fromLane="0" toLane="0" via=":n20_0_0" dir="r" state="M"/>
    <connection from="n21_n22" to="n22_n12" fromLane="0" toLane="0" via=":n22_0_0" dir="l" state="M"/>
    <connection from="n22_n12" to="n12_n1" fromLane="0" toLane="0" via=":n12_3_0" dir="r" state="m"/>
    <connection from="n22_n12" to="n12_n02" fromLane="0" toLane="0" via=":n12_4_0" dir="s" state="m"/>
    <connection from="n22_n12" to="n12_n11" fromLane="0" toLane="0" via=":n12_5_0" dir="l" state="m"/>
    <connection from="n22_n21" to="n21_n11" fromLane="0" toLane="0" via=":n21_0_0" dir="r" state="M"/>
    <connection from="n22_n21" to="n21_n20" fromLane="0" toLane="0" via=":n21_1_0" dir="s" state="M"/>
    <connection from="n22_n21" to="n21_e1" fromLane="0" toLane="0" via=":n21_2_0" dir="l" state="m"/>
    <connection from="s1_n10" to="n10_n20" fromLane="0" toLane="0" via=":n10_6_0" dir="r" state="M"/>
    <connection from="s1_n10" to="n10_n11" fromLane="0" toLane="0" via=":n10_7_0" dir="s" state="M"/>
    <connection from="s1_n10" to="n10_n00" fromLane="0" toLane="0" via=":n10_8_0" dir="l" state="m"/>
    <connection from="w1_n01" to="n01_n00" fromLane="0" toLane="0" via=":n01_9_0" dir="r" state="m"/>
    <connection from="w1_n01" to="n01_n11" fromLane="0" toLane="0" via=":n01_10_0" dir="s" state="m"/>
    <connection from="w1_n01" to="n01_n02" fromLane="0" toLane="0" via=":n01_11_0" dir="l" state="m"/>

    <connection from=":n00_0" to="n00_n10" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n00_1" to="n00_n01" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n01_0" to="n01_w1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n01_1" to="n01_n00" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n01_2" to="n01_n11" fromLane="0" toLane="0" via=":n01_12_0" dir="l" state="m"/>
    <connection from=":n01_12" to="n01_n11" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n01_3" to="n01_n02" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n01_4" to="n01_w1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n01_5" to="n01_n00" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n01_6" to="n01_n11" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n01_7" to="n01_n02" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n01_8" to="n01_w1" fromLane="0" toLane="0" via=":n01_13_0" dir="l" state="m"/>
    <connection from=":n01_13" to="n01_w1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n01_9" to="n01_n00" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n01_10" to="n01_n11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n01_11" to="n01_n02" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n02_0" to="n02_n01" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n02_1" to="n02_n12" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_0" to="n10_n00" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_1" to="n10_s1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n10_2" to="n10_n20" fromLane="0" toLane="0" via=":n10_12_0" dir="l" state="m"/>
    <connection from=":n10_12" to="n10_n20" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n10_3" to="n10_n11" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_4" to="n10_n00" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n10_5" to="n10_s1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n10_6" to="n10_n20" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_7" to="n10_n11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n10_8" to="n10_n00" fromLane="0" toLane="0" via=":n10_13_0" dir="l" state="m"/>
    <connection from=":n10_13" to="n10_n00" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n10_9" to="n10_s1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n10_10" to="n10_n20" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n10_11" to="n10_n11" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n11_0" to="n11_n01" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n11_1" to="n11_n10" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n11_2" to="n11_n21" fromLane="0" toLane="0" via=":n11_12_0" dir="l" state="m"/>
    <connection from=":n11_12" to="n11_n21" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n11_3" to="n11_n12" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n11_4" to="n11_n01" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n11_5" to="n11_n10" fromLane="0" toLane="0" via=":n11_13_0" dir="l" state="m"/>
    <connection from=":n11_13" to="n11_n10" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n11_6" to="n11_n21" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n11_7" to="n11_n12" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n11_8" to="n11_n01" fromLane="0" toLane="0" via=":n11_14_0" dir="l" state="m"/>
    <connection from=":n11_14" to="n11_n01" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n11_9" to="n11_n10" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n11_10" to="n11_n21" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n11_11" to="n11_n12" fromLane="0" toLane="0" via=":n11_15_0" dir="l" state="m"/>
    <connection from=":n11_15" to="n11_n12" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n12_0" to="n12_n02" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n12_1" to="n12_n11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n12_2" to="n12_n22" fromLane="0" toLane="0" via=":n12_12_0" dir="l" state="m"/>
    <connection from=":n12_12" to="n12_n22" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n12_3" to="n12_n1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n12_4" to="n12_n02" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n12_5" to="n12_n11" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n12_6" to="n12_n22" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n12_7" to="n12_n1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n12_8" to="n12_n02" fromLane="0" toLane="0" via=":n12_13_0" dir="l" state="m"/>
    <connection from=":n12_13" to="n12_n02" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n12_9" to="n12_n11" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n12_10" to="n12_n22" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n12_11" to="n12_n1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n20_0" to="n20_n10" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n20_1" to="n20_n21" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n21_0" to="n21_n11" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n21_1" to="n21_n20" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n21_2" to="n21_e1" fromLane="0" toLane="0" via=":n21_12_0" dir="l" state="m"/>
    <connection from=":n21_12" to="n21_e1" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n21_3" to="n21_n22" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n21_4" to="n21_n11" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n21_5" to="n21_n20" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n21_6" to="n21_e1" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n21_7" to="n21_n22" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n21_8" to="n21_n11" fromLane="0" toLane="0" via=":n21_13_0" dir="l" state="m"/>
    <connection from=":n21_13" to="n21_n11" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n21_9" to="n21_n20" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":n21_10" to="n21_e1" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":n21_11" to="n21_n22" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n22_0" to="n22_n12" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":n22_1" to="n22_n21" fromLane="0" toLane="0" dir="r" state="M"/>

</net>
