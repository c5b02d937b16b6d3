<?xml version="1.0" encoding="UTF-8"?>
<!-- Counter-clockwise single-lane ring (right-hand traffic), 30 km/h; arms 50 km/h. -->
<edges>
    <edge id="ring_rE_rN" from="rE" to="rN" numLanes="1" speed="8.33" shape="25.00,0.00 24.62,4.34 23.49,8.55 21.65,12.50 19.15,16.07 16.07,19.15 12.50,21.65 8.55,23.49 4.34,24.62 0.00,25.00"/>
    <edge id="ring_rN_rW" from="rN" to="rW" numLanes="1" speed="8.33" shape="0.00,25.00 -4.34,24.62 -8.55,23.49 -12.50,21.65 -16.07,19.15 -19.15,16.07 -21.65,12.50 -23.49,8.55 -24.62,4.34 -25.00,0.00"/>
    <edge id="ring_rW_rS" from="rW" to="rS" numLanes="1" speed="8.33" shape="-25.00,0.00 -24.62,-4.34 -23.49,-8.55 -21.65,-12.50 -19.15,-16.07 -16.07,-19.15 -12.50,-21.65 -8.55,-23.49 -4.34,-24.62 -0.00,-25.00"/>
    <edge id="ring_rS_rE" from="rS" to="rE" numLanes="1" speed="8.33" shape="-0.00,-25.00 4.34,-24.62 8.55,-23.49 12.50,-21.65 16.07,-19.15 19.15,-16.07 21.65,-12.50 23.49,-8.55 24.62,-4.34 25.00,0.00"/>
    <edge id="in_E" from="aE" to="rE" numLanes="1" speed="13.89"/>
    <edge id="out_E" from="rE" to="aE" numLanes="1" speed="13.89"/>
    <edge id="in_N" from="aN" to="rN" numLanes="1" speed="13.89"/>
    <edge id="out_N" from="rN" to="aN" numLanes="1" speed="13.89"/>
    <edge id="in_W" from="aW" to="rW" numLanes="1" speed="13.89"/>
    <edge id="out_W" from="rW" to="aW" numLanes="1" speed="13.89"/>
    <edge id="in_S" from="aS" to="rS" numLanes="1" speed="13.89"/>
    <edge id="out_S" from="rS" to="aS" numLanes="1" speed="13.89"/>
    <roundabout nodes="rE rN rW rS" edges="ring_rE_rN ring_rN_rW ring_rW_rS ring_rS_rE"/>
</edges>
