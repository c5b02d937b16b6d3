<?xml version="1.0" encoding="UTF-8"?>
<!-- Entries from all four arms, leaving after one, two or three quarters of the ring
     (continuous, simultaneous rotation); three cars per route (24 vehicles). -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" minGap="2.5" accel="2.6" decel="4.5" sigma="0.3"/>
    <route id="E_1" edges="in_E ring_rE_rN out_N"/>
    <route id="E_3" edges="in_E ring_rE_rN ring_rN_rW ring_rW_rS out_S"/>
    <route id="N_2" edges="in_N ring_rN_rW ring_rW_rS out_S"/>
    <route id="N_3" edges="in_N ring_rN_rW ring_rW_rS ring_rS_rE out_E"/>
    <route id="W_1" edges="in_W ring_rW_rS out_S"/>
    <route id="W_2" edges="in_W ring_rW_rS ring_rS_rE out_E"/>
    <route id="S_3" edges="in_S ring_rS_rE ring_rE_rN ring_rN_rW out_W"/>
    <route id="S_2" edges="in_S ring_rS_rE ring_rE_rN out_N"/>
    <flow id="f_E_1" type="car" route="E_1" begin="0.0" end="30.0" number="3" departSpeed="max"/>
    <flow id="f_E_3" type="car" route="E_3" begin="0.5" end="30.5" number="3" departSpeed="max"/>
    <flow id="f_N_2" type="car" route="N_2" begin="1.0" end="31.0" number="3" departSpeed="max"/>
    <flow id="f_N_3" type="car" route="N_3" begin="1.5" end="31.5" number="3" departSpeed="max"/>
    <flow id="f_W_1" type="car" route="W_1" begin="2.0" end="32.0" number="3" departSpeed="max"/>
    <flow id="f_W_2" type="car" route="W_2" begin="2.5" end="32.5" number="3" departSpeed="max"/>
    <flow id="f_S_3" type="car" route="S_3" begin="3.0" end="33.0" number="3" departSpeed="max"/>
    <flow id="f_S_2" type="car" route="S_2" begin="3.5" end="33.5" number="3" departSpeed="max"/>
</routes>
