<?xml version="1.0" encoding="UTF-8"?>
<!-- Two streams of eight passenger cars each (16 vehicles), one per lane, entering at 20 m/s
     (lane 1 a little faster), with lane changes allowed: followers at 15-40 m under the lights. -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5"
           sigma="0.3" speedFactor="1.0" speedDev="0.08"/>
    <route id="through" edges="approach tube away"/>
    <flow id="right_lane" type="car" route="through" begin="0" end="14" number="8" departLane="0" departSpeed="18" departPos="base"/>
    <flow id="left_lane"  type="car" route="through" begin="1" end="15" number="8" departLane="1" departSpeed="21" departPos="base"/>
</routes>
