<?xml version="1.0" encoding="UTF-8"?>
<!-- Five routes with left and right turns at intersections, four cars each (20 vehicles). -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5" sigma="0.3"/>
    <route id="w_loop" edges="w1_n01 n01_n11 n11_n10 n10_n20 n20_n21 n21_e1"/>
    <route id="s_turns" edges="s1_n10 n10_n11 n11_n01 n01_n02 n02_n12 n12_n1"/>
    <route id="e_turns" edges="e1_n21 n21_n22 n22_n12 n12_n11 n11_n10 n10_s1"/>
    <route id="n_turns" edges="n1_n12 n12_n02 n02_n01 n01_n00 n00_n10 n10_s1"/>
    <route id="w_zigzag" edges="w1_n01 n01_n02 n02_n12 n12_n11 n11_n21 n21_e1"/>
    <flow id="f_w_loop" type="car" route="w_loop" begin="0" end="25" number="4" departSpeed="max"/>
    <flow id="f_s_turns" type="car" route="s_turns" begin="1" end="26" number="4" departSpeed="max"/>
    <flow id="f_e_turns" type="car" route="e_turns" begin="2" end="27" number="4" departSpeed="max"/>
    <flow id="f_n_turns" type="car" route="n_turns" begin="3" end="28" number="4" departSpeed="max"/>
    <flow id="f_w_zigzag" type="car" route="w_zigzag" begin="4" end="29" number="4" departSpeed="max"/>
</routes>
