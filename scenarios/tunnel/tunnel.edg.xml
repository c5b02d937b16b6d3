<?xml version="1.0" encoding="UTF-8"?>
<!-- 80 km/h inside the tunnel, 100 km/h outside. Lanes 3.5 m wide: lane 0 (right) centred at
     y = -5.25, lane 1 at y = -1.75. Speeds in m/s. -->
<edges>
    <edge id="approach" from="w"      to="portal" numLanes="2" speed="27.78" width="3.5"/>
    <edge id="tube"     from="portal" to="exit"   numLanes="2" speed="22.22" width="3.5"/>
    <edge id="away"     from="exit"   to="e"      numLanes="2" speed="27.78" width="3.5"/>
</edges>
