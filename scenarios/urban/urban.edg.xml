<?xml version="1.0" encoding="UTF-8"?>
<!-- Two-way single-lane streets, 50 km/h. -->
<edges>
    <edge id="n00_n10" from="n00" to="n10" numLanes="1" speed="13.89"/>
    <edge id="n10_n00" from="n10" to="n00" numLanes="1" speed="13.89"/>
    <edge id="n00_n01" from="n00" to="n01" numLanes="1" speed="13.89"/>
    <edge id="n01_n00" from="n01" to="n00" numLanes="1" speed="13.89"/>
    <edge id="n01_n11" from="n01" to="n11" numLanes="1" speed="13.89"/>
    <edge id="n11_n01" from="n11" to="n01" numLanes="1" speed="13.89"/>
    <edge id="n01_n02" from="n01" to="n02" numLanes="1" speed="13.89"/>
    <edge id="n02_n01" from="n02" to="n01" numLanes="1" speed="13.89"/>
    <edge id="n02_n12" from="n02" to="n12" numLanes="1" speed="13.89"/>
    <edge id="n12_n02" from="n12" to="n02" numLanes="1" speed="13.89"/>
    <edge id="n10_n20" from="n10" to="n20" numLanes="1" speed="13.89"/>
    <edge id="n20_n10" from="n20" to="n10" numLanes="1" speed="13.89"/>
    <edge id="n10_n11" from="n10" to="n11" numLanes="1" speed="13.89"/>
    <edge id="n11_n10" from="n11" to="n10" numLanes="1" speed="13.89"/>
    <edge id="n11_n21" from="n11" to="n21" numLanes="1" speed="13.89"/>
    <edge id="n21_n11" from="n21" to="n11" numLanes="1" speed="13.89"/>
    <edge id="n11_n12" from="n11" to="n12" numLanes="1" speed="13.89"/>
    <edge id="n12_n11" from="n12" to="n11" numLanes="1" speed="13.89"/>
    <edge id="n12_n22" from="n12" to="n22" numLanes="1" speed="13.89"/>
    <edge id="n22_n12" from="n22" to="n12" numLanes="1" speed="13.89"/>
    <edge id="n20_n21" from="n20" to="n21" numLanes="1" speed="13.89"/>
    <edge id="n21_n20" from="n21" to="n20" numLanes="1" speed="13.89"/>
    <edge id="n21_n22" from="n21" to="n22" numLanes="1" speed="13.89"/>
    <edge id="n22_n21" from="n22" to="n21" numLanes="1" speed="13.89"/>
    <edge id="w1_n01" from="w1" to="n01" numLanes="1" speed="13.89"/>
    <edge id="n01_w1" from="n01" to="w1" numLanes="1" speed="13.89"/>
    <edge id="n21_e1" from="n21" to="e1" numLanes="1" speed="13.89"/>
    <edge id="e1_n21" from="e1" to="n21" numLanes="1" speed="13.89"/>
    <edge id="s1_n10" from="s1" to="n10" numLanes="1" speed="13.89"/>
    <edge id="n10_s1" from="n10" to="s1" numLanes="1" speed="13.89"/>
    <edge id="n12_n1" from="n12" to="n1" numLanes="1" speed="13.89"/>
    <edge id="n1_n12" from="n1" to="n12" numLanes="1" speed="13.89"/>
</edges>
