<?xml version="1.0" encoding="UTF-8"?>
<!-- occsim generated junction four_way: 4 arms (S 270.0 deg x1, E 0.0 deg x1, N 90.0 deg x1, W 180.0 deg x1); ego straight; the cross road has priority -->
<nodes>
    <node id="J" x="0.00" y="0.00" type="priority"/>
    <node id="S" x="-0.00" y="-150.00" type="priority"/>
    <node id="E" x="150.00" y="0.00" type="priority"/>
    <node id="N" x="0.00" y="150.00" type="priority"/>
    <node id="W" x="-150.00" y="0.00" type="priority"/>
</nodes>
