<?xml version="1.0" encoding="UTF-8"?>
<!-- One lane each way on the same nodes: an undivided two-lane road. The 3-D shape carries
     the elevation profile (SUMO does no vertical occlusion; occsim computes it from this). -->
<edges>
    <edge id="E0" from="W" to="E" numLanes="1" speed="30.00" width="3.50"
          shape="0.00,0.00,0.00 250.00,0.00,0.00 329.16,0.00,10.00 408.32,0.00,0.00 658.32,0.00,0.00"/>
    <edge id="-E0" from="E" to="W" numLanes="1" speed="30.00" width="3.50"
          shape="658.32,0.00,0.00 408.32,0.00,0.00 329.16,0.00,10.00 250.00,0.00,0.00 0.00,0.00,0.00"/>
</edges>
