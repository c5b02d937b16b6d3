<?xml version="1.0" encoding="UTF-8"?>
<!-- 3 x 3 grid of 100 m blocks, traffic light in the centre, four entry stubs. -->
<nodes>
    <node id="n00" x="0.0" y="0.0" type="priority"/>
    <node id="n01" x="0.0" y="100.0" type="priority"/>
    <node id="n02" x="0.0" y="200.0" type="priority"/>
    <node id="n10" x="100.0" y="0.0" type="priority"/>
    <node id="n11" x="100.0" y="100.0" type="traffic_light"/>
    <node id="n12" x="100.0" y="200.0" type="priority"/>
    <node id="n20" x="200.0" y="0.0" type="priority"/>
    <node id="n21" x="200.0" y="100.0" type="priority"/>
    <node id="n22" x="200.0" y="200.0" type="priority"/>
    <node id="w1" x="-100.0" y="100.0" type="priority"/>
    <node id="e1" x="300.0" y="100.0" type="priority"/>
    <node id="s1" x="100.0" y="-100.0" type="priority"/>
    <node id="n1" x="100.0" y="300.0" type="priority"/>
</nodes>
