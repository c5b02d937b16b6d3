<?xml version="1.0" encoding="UTF-8"?>
<!-- A car stops at the end of the approach for 16 s and blocks the lane. The two cars behind it
     queue; each, once it has stood for the .sumocfg's time-to-teleport (3 s), is teleported past
     the blocker onto the exit (jammed.0 at about 12.5 s, jammed.1 at about 21 s), a few metres
     ahead of it, and arrives 20 m down the exit about 5 s later, in view of the blocker until it
     leaves. No driver imperfection (sigma 0): the same events whatever the seed. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5"
           sigma="0" speedFactor="1.0" speedDev="0"/>
    <vehicle id="blocker" type="car" depart="0" departPos="70" departSpeed="0" arrivalPos="30">
        <route edges="approach exit"/>
        <stop lane="approach_0" endPos="95" duration="16"/>
    </vehicle>
    <vehicle id="jammed.0" type="car" depart="0" departPos="55" departSpeed="5" arrivalPos="20">
        <route edges="approach exit"/>
    </vehicle>
    <vehicle id="jammed.1" type="car" depart="0" departPos="40" departSpeed="5" arrivalPos="20">
        <route edges="approach exit"/>
    </vehicle>
</routes>
