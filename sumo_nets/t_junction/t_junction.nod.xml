<?xml version="1.0" encoding="UTF-8"?>
<!-- T junction: the main road runs west-east through J, the stem comes from the south. -->
<nodes>
    <node id="J" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="W" x="-200.00" y="0.00" z="0.00" type="priority"/>
    <node id="E" x="200.00" y="0.00" z="0.00" type="priority"/>
    <node id="S" x="0.00" y="-100.00" z="0.00" type="priority"/>
</nodes>
