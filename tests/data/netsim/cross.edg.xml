<?xml version="1.0" encoding="UTF-8"?>
<!-- 50 km/h streets; J->E has two lanes, the right one (index 0) shared
     by buses and cars, the left one cars only. -->
<edges>
  <edge id="WJ" from="W" to="J" numLanes="1" speed="13.89"/>
  <edge id="SJ" from="S" to="J" numLanes="1" speed="13.89"/>
  <edge id="NJ" from="N" to="J" numLanes="1" speed="13.89"/>
  <edge id="JE" from="J" to="E" numLanes="2" speed="13.89">
    <lane index="1" disallow="bus"/>
  </edge>
  <edge id="EJ" from="E" to="J" numLanes="1" speed="13.89"/>
  <edge id="JW" from="J" to="W" numLanes="1" speed="13.89"/>
  <edge id="JS" from="J" to="S" numLanes="1" speed="13.89"/>
  <edge id="JN" from="J" to="N" numLanes="1" speed="13.89"/>
</edges>
