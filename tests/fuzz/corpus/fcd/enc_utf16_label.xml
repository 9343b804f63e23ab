<?xml version="1.0" encoding="UTF-16"?>
<fcd-export>
  <timestep time="0.00">
    <vehicle id="car0" x="1" y="2" angle="0" type="car" speed="0" pos="0" lane="e0_0" slope="0"/>
  </timestep>
</fcd-export>
