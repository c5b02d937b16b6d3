<?xml version="1.0" encoding="UTF-8"?>
<!-- Four-arm roundabout of radius 25 m; arms 175 m long. -->
<nodes>
    <node id="rE" x="25.00" y="0.00" type="priority"/>
    <node id="rN" x="0.00" y="25.00" type="priority"/>
    <node id="rW" x="-25.00" y="0.00" type="priority"/>
    <node id="rS" x="-0.00" y="-25.00" type="priority"/>
    <node id="aE" x="200.0" y="0.0" type="priority"/>
    <node id="aN" x="0.0" y="200.0" type="priority"/>
    <node id="aW" x="-200.0" y="0.0" type="priority"/>
    <node id="aS" x="0.0" y="-200.0" type="priority"/>
</nodes>
