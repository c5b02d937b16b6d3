<?xml version="1.0" encoding="UTF-8"?>
<!-- A single-lane road, west to east: the approach, a slow exit past the junction, and beyond. -->
<nodes>
    <node id="w" x="0.0"   y="0.0"/>
    <node id="m" x="100.0" y="0.0"/>
    <node id="e" x="180.0" y="0.0"/>
    <node id="f" x="400.0" y="0.0"/>
</nodes>
