<?xml version="1.0" encoding="UTF-8"?>
<!-- The middle section has a lower limit: platoons slow down and speed up again
     (the range-change case). Speeds in m/s. -->
<edges>
    <edge id="fast_in"  from="w"  to="m1" numLanes="3" speed="33.33"/>
    <edge id="slow"     from="m1" to="m2" numLanes="3" speed="22.22"/>
    <edge id="fast_out" from="m2" to="e"  numLanes="3" speed="33.33"/>
</edges>
