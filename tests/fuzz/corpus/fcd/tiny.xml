<fcd-export>
<timestep time="1.00">
<vehicle id="a" x="1" y="2" angle="0" type="car" speed="1" pos="1" lane="e0_0"/>
</timestep>
<timestep time="2.00"/>
</fcd-export>
