<?xml version="1.0" encoding="UTF-8"?>
<!-- Turns used by the bus lines and the car flows. -->
<connections>
  <connection from="WJ" to="JE" fromLane="0" toLane="0"/>
  <connection from="WJ" to="JE" fromLane="0" toLane="1"/>
  <connection from="SJ" to="JE" fromLane="0" toLane="0"/>
  <connection from="NJ" to="JS" fromLane="0" toLane="0"/>
  <connection from="SJ" to="JN" fromLane="0" toLane="0"/>
  <connection from="EJ" to="JW" fromLane="0" toLane="0"/>
</connections>
