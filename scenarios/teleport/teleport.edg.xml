<?xml version="1.0" encoding="UTF-8"?>
<!-- The exit is slow (3 m/s): a car that SUMO teleports onto it stays in view of the car it
     jumped past for seconds. Speeds in m/s. -->
<edges>
    <edge id="approach" from="w" to="m" numLanes="1" speed="13.89"/>
    <edge id="exit"     from="m" to="e" numLanes="1" speed="3.0"/>
    <edge id="beyond"   from="e" to="f" numLanes="1" speed="13.89"/>
</edges>
