<?xml version="1.0" encoding="UTF-8"?>
<!-- Straight three-lane highway, west to east, 3 km. -->
<nodes>
    <node id="w"  x="0.0"    y="0.0"/>
    <node id="m1" x="900.0"  y="0.0"/>
    <node id="m2" x="1500.0" y="0.0"/>
    <node id="e"  x="3000.0" y="0.0"/>
</nodes>
