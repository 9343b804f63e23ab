<?xml version="1.0" encoding="UTF-8"?>
<!-- Two bus lines sharing the stop "shared" after the signalised junction J,
     and car demand on every arm. Buses end their trips at E (arrivals at
     the route end are normal). -->
<routes>
  <vType id="bus" vClass="bus" length="12" minGap="1" accel="1.2" decel="4.0" maxSpeed="13.89" sigma="0.5" color="red"/>
  <vType id="car" vClass="passenger" length="5" minGap="2.5" accel="2.6" decel="4.5" sigma="0.5" color="yellow"/>
  <route id="lineA" edges="WJ JE"/>
  <route id="lineB" edges="SJ JE"/>
  <flow id="A" type="bus" route="lineA" line="A" begin="0" end="3600" period="90" departSpeed="max"/>
  <flow id="B" type="bus" route="lineB" line="B" begin="45" end="3600" period="90" departSpeed="max"/>
  <flow id="carWE" type="car" from="WJ" to="JE" begin="0" end="3600" vehsPerHour="300" departSpeed="max" departLane="best"/>
  <flow id="carEW" type="car" from="EJ" to="JW" begin="0" end="3600" vehsPerHour="300" departSpeed="max"/>
  <flow id="carNS" type="car" from="NJ" to="JS" begin="0" end="3600" vehsPerHour="200" departSpeed="max"/>
  <flow id="carSN" type="car" from="SJ" to="JN" begin="0" end="3600" vehsPerHour="200" departSpeed="max"/>
</routes>
