<?xml version="1.0" encoding="UTF-8"?>
<!-- Urban grid: 4 x 4 junction nodes, 3 x 3 blocks of 100 m. Columns A-D at x = 0, 100, 200, 300;
     rows 0-3 at y = 0, 100, 200, 300. Row 1 is the major road (priority junctions along it,
     the row's edges rank highest), and so is row 0 at its own junctions; rows 2 and 3 are
     residential (right_before_left, apart from the two top corners). No traffic lights. -->
<nodes>
    <node id="A0" x="0.00" y="0.00" type="priority"/>
    <node id="B0" x="100.00" y="0.00" type="priority"/>
    <node id="C0" x="200.00" y="0.00" type="priority"/>
    <node id="D0" x="300.00" y="0.00" type="priority"/>
    <node id="A1" x="0.00" y="100.00" type="priority"/>
    <node id="B1" x="100.00" y="100.00" type="priority"/>
    <node id="C1" x="200.00" y="100.00" type="priority"/>
    <node id="D1" x="300.00" y="100.00" type="priority"/>
    <node id="A2" x="0.00" y="200.00" type="right_before_left"/>
    <node id="B2" x="100.00" y="200.00" type="right_before_left"/>
    <node id="C2" x="200.00" y="200.00" type="right_before_left"/>
    <node id="D2" x="300.00" y="200.00" type="right_before_left"/>
    <node id="A3" x="0.00" y="300.00" type="priority"/>
    <node id="B3" x="100.00" y="300.00" type="right_before_left"/>
    <node id="C3" x="200.00" y="300.00" type="right_before_left"/>
    <node id="D3" x="300.00" y="300.00" type="priority"/>
</nodes>
