<?xml version="1.0" encoding="UTF-8"?>

<!-- Hand-written in the form of SUMO 1.15's fcd-output, on the busca ring of
     L = 12 cells (66 m) and N = 2 lanes in 3 edges of 22 m (what busca net
     makes for 12 cells and 2 lanes). A person and extra attributes are
     skipped; the last timestep is empty. Expected results: test_fcd.c. -->

<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/fcd_file.xsd">
    <timestep time="0.00">
        <vehicle id="bus0" x="14.11" y="0.00" angle="0.00" type="bus" speed="0.00" pos="0.00" lane="e0_0" slope="0.00" acceleration="0.00"/>
        <vehicle id="car1" x="-6.47" y="9.31" angle="212.73" type="car" speed="10.00" pos="11.00" lane="e1_1" slope="0.00" acceleration="1.20"/>
        <person id="p0" x="15.00" y="1.00" angle="0.00" speed="0.00" pos="0.00" edge="e0" slope="0.00"/>
    </timestep>
    <timestep time="1.65">
        <vehicle id="bus0" x="12.48" y="7.88" angle="337.50" type="bus" speed="5.00" pos="8.25" lane="e0_0" slope="0.00"/>
        <vehicle id="car1" x="-7.32" y="-5.94" angle="260.00" type="car" speed="20.00" pos="22.00" lane="e1_1" slope="0.00"/>
    </timestep>
    <timestep time="3.30"/>
</fcd-export>
