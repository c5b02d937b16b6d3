<?xml version="1.0" encoding="UTF-8"?>
<!-- One tube of a twin-tube road tunnel, two lanes eastbound: 100 m of open road, 600 m of
     tunnel (x 100..700, its ceiling lights in tunnel.lights.json), 100 m of open road. -->
<nodes>
    <node id="w"      x="0.0"   y="0.0"/>
    <node id="portal" x="100.0" y="0.0"/>
    <node id="exit"   x="700.0" y="0.0"/>
    <node id="e"      x="800.0" y="0.0"/>
</nodes>
