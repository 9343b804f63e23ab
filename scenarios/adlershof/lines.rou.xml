<?xml version="1.0" encoding="UTF-8"?>
<!-- written by make.py: two bus lines and the car demand -->
<routes>
  <vType id="bus" vClass="bus" length="12" minGap="2.5" accel="1.2" decel="4" maxSpeed="13.89" color="red"/>
  <vType id="car" vClass="passenger" color="yellow"/>
  <route id="line1" edges="48858193#0 48858193#2 -578917008 -318210371#2 -318210371#1 -318210371#0 142575678#0 142575678#1 38160000 -172013798#3 -172013798#2 -172013798#0 -147859765#5 -147859765#4 -147859765#2 -147859765#1 -147859765#0 114024903#0 114024903#1 114024903#2 114024903#3 114024903#4 -38507369#0 -81096582#2 -81096582#1 -81096582#0 81096576 -143308560#1 670062902#2 670062902#3 143308542#0 143308542#3 143308542#4 143308542#6 143308542#7 143308542#8 143308542#11 143308542#13 143308542#14 143308542#15 143308542#16 143308552#1 143308549#1 143308549#2 143308549#4 52036180#1 52036180#2 52036180#4"/>
  <route id="line2" edges="70130339#0 70130339#1 70130339#2 118262353#0 118262353#1 118262353#2 -38915290#1 -38915290#0 -318210378#5 -318210378#4 -318210378#3 -318210378#2 -318210378#0 -318210377#0 -31050360#2 143308552#1 143308549#1 143308549#2 143308549#4 52036180#1 52036180#2 52036180#4"/>
  <flow id="bus1" type="bus" route="line1" line="1" begin="0" end="9000" period="240" departSpeed="max" departLane="best"/>
  <flow id="bus2" type="bus" route="line2" line="2" begin="120" end="9000" period="480" departSpeed="max" departLane="best"/>
  <flow id="cars0" type="car" from="46039050#0" to="52036180#4" begin="0" end="9000" vehsPerHour="300" departSpeed="max" departLane="best"/>
  <flow id="cars1" type="car" from="206889086#1" to="143308532#0" begin="0" end="9000" vehsPerHour="300" departSpeed="max" departLane="best"/>
  <flow id="cars2" type="car" from="70130339#0" to="52036180#4" begin="0" end="9000" vehsPerHour="200" departSpeed="max" departLane="best"/>
  <flow id="cars3" type="car" from="48858193#0" to="190083610" begin="0" end="9000" vehsPerHour="150" departSpeed="max" departLane="best"/>
  <flow id="cars4" type="car" from="190083610" to="142575667#0" begin="0" end="9000" vehsPerHour="150" departSpeed="max" departLane="best"/>
  <flow id="cars5" type="car" from="46039050#0" to="31050360#0" begin="0" end="9000" vehsPerHour="100" departSpeed="max" departLane="best"/>
</routes>
