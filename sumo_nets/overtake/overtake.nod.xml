<?xml version="1.0" encoding="UTF-8"?>
<!-- A long straight undivided two-lane highway. -->
<nodes>
    <node id="W" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="E" x="2000.00" y="0.00" z="0.00" type="priority"/>
</nodes>
