<?xml version="1.0" encoding="UTF-8"?>
<!-- Blind summit: 250 m flat, 7.2 deg up 10 m, 7.2 deg down 10 m, 250 m flat.
     The run of a 10 m rise at 7.2 deg is 10 / tan(7.2 deg) = 79.16 m. -->
<nodes>
    <node id="W" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="E" x="658.32" y="0.00" z="0.00" type="priority"/>
</nodes>
