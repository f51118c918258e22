<?xml version="1.0" encoding="UTF-8"?>
<!-- Opposite lanes share the centre line (netconvert option opposites.guess). -->
<edges>
    <edge id="E0" from="W" to="E" numLanes="1" speed="20.00" width="3.50"/>
    <edge id="-E0" from="E" to="W" numLanes="1" speed="20.00" width="3.50"/>
</edges>
