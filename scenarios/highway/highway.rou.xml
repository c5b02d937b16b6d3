<?xml version="1.0" encoding="UTF-8"?>
<!-- Three platoons, one per lane, of six passenger cars each (18 vehicles), departing
     0.5 s apart at 20 m/s (10 m gaps) and spreading as they speed up. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5"
           sigma="0.3" speedFactor="1.0" speedDev="0.05"/>
    <route id="through" edges="fast_in slow fast_out"/>
    <flow id="platoon_right"  type="car" route="through" begin="0" end="3" number="6" departLane="0" departSpeed="20" departPos="base"/>
    <flow id="platoon_middle" type="car" route="through" begin="1" end="4" number="6" departLane="1" departSpeed="20" departPos="base"/>
    <flow id="platoon_left"   type="car" route="through" begin="2" end="5" number="6" departLane="2" departSpeed="20" departPos="base"/>
</routes>
