<?xml version="1.0" encoding="UTF-8"?>
<fcd-export xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/fcd_file.xsd">
    <timestep time="0.00">
        <vehicle id="bus0" x="48.57" y="0.00" angle="3.27" type="bus" speed="16.67" pos="0.00" lane="e0_0" slope="0.00"/>
        <vehicle id="bus1" x="48.18" y="6.09" angle="356.07" type="bus" speed="16.67" pos="5.50" lane="e0_0" slope="0.00"/>
        <vehicle id="car2" x="45.01" y="5.69" angle="356.07" type="car" speed="16.67" pos="5.50" lane="e0_1" slope="0.00"/>
        <vehicle id="bus3" x="47.04" y="12.08" angle="348.87" type="bus" speed="16.67" pos="11.00" lane="e0_0" slope="0.00"/>
        <vehicle id="car4" x="43.94" y="11.28" angle="348.87" type="car" speed="16.67" pos="11.00" lane="e0_1" slope="0.00"/>
        <vehicle id="car5" x="28.92" y="34.96" angle="312.87" type="car" speed="16.67" pos="16.50" lane="e1_1" slope="0.00"/>
        <vehicle id="bus6" x="20.68" y="43.95" angle="298.47" type="bus" speed="16.67" pos="5.50" lane="e2_0" slope="0.00"/>
        <vehicle id="bus7" x="-20.68" y="43.95" angle="248.07" type="bus" speed="16.67" pos="0.00" lane="e4_0" slope="0.00"/>
        <vehicle id="bus8" x="-35.40" y="33.25" angle="226.47" type="bus" speed="16.67" pos="16.50" lane="e4_0" slope="0.00"/>
        <vehicle id="car9" x="-33.07" y="31.06" angle="226.47" type="car" speed="16.67" pos="16.50" lane="e4_1" slope="0.00"/>
        <vehicle id="car10" x="-36.70" y="26.67" angle="219.27" type="car" speed="16.67" pos="0.00" lane="e5_1" slope="0.00"/>
        <vehicle id="bus11" x="-45.16" y="17.88" angle="204.87" type="bus" speed="16.67" pos="11.00" lane="e5_0" slope="0.00"/>
        <vehicle id="car12" x="-43.94" y="11.28" angle="197.67" type="car" speed="16.67" pos="16.50" lane="e5_1" slope="0.00"/>
        <vehicle id="bus13" x="-45.16" y="-17.88" angle="161.67" type="bus" speed="16.67" pos="16.50" lane="e6_0" slope="0.00"/>
        <vehicle id="car14" x="-36.70" y="-26.67" angle="147.27" type="car" speed="16.67" pos="5.50" lane="e7_1" slope="0.00"/>
        <vehicle id="car15" x="-33.07" y="-31.06" angle="140.07" type="car" speed="16.67" pos="11.00" lane="e7_1" slope="0.00"/>
        <vehicle id="bus16" x="-26.02" y="-41.01" angle="125.67" type="bus" speed="16.67" pos="0.00" lane="e8_0" slope="0.00"/>
        <vehicle id="car17" x="-9.10" y="-47.71" angle="104.07" type="car" speed="16.67" pos="16.50" lane="e8_0" slope="0.00"/>
        <vehicle id="bus18" x="20.68" y="-43.95" angle="68.07" type="bus" speed="16.67" pos="0.00" lane="e10_0" slope="0.00"/>
        <vehicle id="car19" x="45.16" y="-17.88" angle="24.87" type="car" speed="16.67" pos="11.00" lane="e11_0" slope="0.00"/>
    </timestep>
    <timestep time="1.65">
        <vehicle id="bus0" x="48.57" y="0.00" angle="3.27" type="bus" speed="0.00" pos="0.00" lane="e0_0" slope="0.00"/>
        <vehicle id="bus1" x="48.18" y="6.09" angle="356.07" type="bus" speed="0.00" pos="5.50" lane="e0_0" slope="0.00"/>
        <vehicle id="car2" x="45.01" y="5.69" angle="356.07" type="car" speed="0.00" pos="5.50" lane="e0_1" slope="0.00"/>
        <vehicle id="bus3" x="30.96" y="37.42" angle="312.87" type="bus" speed="16.67" pos="16.50" lane="e1_0" slope="0.00"/>
        <vehicle id="car4" x="33.07" y="31.06" angle="320.07" type="car" speed="13.33" pos="11.00" lane="e1_1" slope="0.00"/>
        <vehicle id="car5" x="2.85" y="45.28" angle="276.87" type="car" speed="16.67" pos="0.00" lane="e3_1" slope="0.00"/>
        <vehicle id="bus6" x="-9.10" y="47.71" angle="262.47" type="bus" speed="16.67" pos="11.00" lane="e3_0" slope="0.00"/>
        <vehicle id="bus7" x="-30.96" y="37.42" angle="233.67" type="bus" speed="6.67" pos="11.00" lane="e4_0" slope="0.00"/>
        <vehicle id="bus8" x="-42.56" y="23.40" angle="212.07" type="bus" speed="6.67" pos="5.50" lane="e5_0" slope="0.00"/>
        <vehicle id="car9" x="-33.07" y="31.06" angle="226.47" type="car" speed="0.00" pos="16.50" lane="e4_1" slope="0.00"/>
        <vehicle id="car10" x="-42.18" y="16.70" angle="204.87" type="car" speed="6.67" pos="11.00" lane="e5_1" slope="0.00"/>
        <vehicle id="bus11" x="-47.04" y="-12.08" angle="168.87" type="bus" speed="16.67" pos="11.00" lane="e6_0" slope="0.00"/>
        <vehicle id="car12" x="-42.18" y="-16.70" angle="161.67" type="car" speed="16.67" pos="16.50" lane="e6_1" slope="0.00"/>
        <vehicle id="bus13" x="-42.56" y="-23.40" angle="154.47" type="bus" speed="3.33" pos="0.00" lane="e7_0" slope="0.00"/>
        <vehicle id="car14" x="-30.96" y="-37.42" angle="132.87" type="car" speed="6.67" pos="16.50" lane="e7_0" slope="0.00"/>
        <vehicle id="car15" x="-14.02" y="-43.15" angle="111.27" type="car" speed="13.33" pos="11.00" lane="e8_1" slope="0.00"/>
        <vehicle id="bus16" x="3.05" y="-48.47" angle="89.67" type="bus" speed="16.67" pos="5.50" lane="e9_0" slope="0.00"/>
        <vehicle id="car17" x="19.32" y="-41.05" angle="68.07" type="car" speed="16.67" pos="0.00" lane="e10_1" slope="0.00"/>
        <vehicle id="bus18" x="42.56" y="-23.40" angle="32.07" type="bus" speed="16.67" pos="5.50" lane="e11_0" slope="0.00"/>
        <vehicle id="car19" x="45.37" y="0.00" angle="3.27" type="car" speed="10.00" pos="0.00" lane="e0_1" slope="0.00"/>
    </timestep>
    <timestep time="3.30">
        <vehicle id="bus0" x="48.57" y="0.00" angle="3.27" type="bus" speed="0.00" pos="0.00" lane="e0_0" slope="0.00"/>
        <vehicle id="bus1" x="47.04" y="12.08" angle="348.87" type="bus" speed="3.33" pos="11.00" lane="e0_0" slope="0.00"/>
        <vehicle id="car2" x="43.94" y="11.28" angle="348.87" type="car" speed="3.33" pos="11.00" lane="e0_1" slope="0.00"/>
        <vehicle id="bus3" x="9.10" y="47.71" angle="284.07" type="bus" speed="13.33" pos="16.50" lane="e2_0" slope="0.00"/>
        <vehicle id="car4" x="8.50" y="44.56" angle="284.07" type="car" speed="16.67" pos="16.50" lane="e2_1" slope="0.00"/>
        <vehicle id="car5" x="-24.31" y="38.31" angle="240.87" type="car" speed="16.67" pos="5.50" lane="e4_1" slope="0.00"/>
        <vehicle id="bus6" x="-26.02" y="41.01" angle="240.87" type="bus" speed="10.00" pos="5.50" lane="e4_0" slope="0.00"/>
        <vehicle id="bus7" x="-39.29" y="28.55" angle="219.27" type="bus" speed="6.67" pos="0.00" lane="e5_0" slope="0.00"/>
        <vehicle id="bus8" x="-47.04" y="12.08" angle="197.67" type="bus" speed="6.67" pos="16.50" lane="e5_0" slope="0.00"/>
        <vehicle id="car9" x="-36.70" y="26.67" angle="219.27" type="car" speed="3.33" pos="0.00" lane="e5_1" slope="0.00"/>
        <vehicle id="car10" x="-45.37" y="0.00" angle="183.27" type="car" speed="10.00" pos="0.00" lane="e6_1" slope="0.00"/>
        <vehicle id="bus11" x="-45.16" y="-17.88" angle="161.67" type="bus" speed="3.33" pos="16.50" lane="e6_0" slope="0.00"/>
        <vehicle id="car12" x="-24.31" y="-38.31" angle="125.67" type="car" speed="16.67" pos="0.00" lane="e8_1" slope="0.00"/>
        <vehicle id="bus13" x="-35.40" y="-33.25" angle="140.07" type="bus" speed="6.67" pos="11.00" lane="e7_0" slope="0.00"/>
        <vehicle id="car14" x="-15.01" y="-46.19" angle="111.27" type="car" speed="10.00" pos="11.00" lane="e8_0" slope="0.00"/>
        <vehicle id="car15" x="14.02" y="-43.15" angle="75.27" type="car" speed="16.67" pos="16.50" lane="e9_1" slope="0.00"/>
        <vehicle id="bus16" x="30.96" y="-37.42" angle="53.67" type="bus" speed="16.67" pos="11.00" lane="e10_0" slope="0.00"/>
        <vehicle id="car17" x="39.76" y="-21.86" angle="32.07" type="car" speed="16.67" pos="5.50" lane="e11_1" slope="0.00"/>
        <vehicle id="bus18" x="48.18" y="-6.09" angle="10.47" type="bus" speed="10.00" pos="22.00" lane="e11_0" slope="0.00"/>
        <vehicle id="car19" x="45.37" y="0.00" angle="3.27" type="car" speed="0.00" pos="0.00" lane="e0_1" slope="0.00"/>
    </timestep>
    <timestep time="4.95">
        <vehicle id="bus0" x="48.18" y="6.09" angle="356.07" type="bus" speed="3.33" pos="5.50" lane="e0_0" slope="0.00"/>
        <vehicle id="bus1" x="42.56" y="23.40" angle="334.47" type="bus" speed="6.67" pos="0.00" lane="e1_0" slope="0.00"/>
        <vehicle id="car2" x="39.76" y="21.86" angle="334.47" type="car" speed="6.67" pos="0.00" lane="e1_1" slope="0.00"/>
        <vehicle id="bus3" x="-20.68" y="43.95" angle="248.07" type="bus" speed="16.67" pos="0.00" lane="e4_0" slope="0.00"/>
        <vehicle id="car4" x="-19.32" y="41.05" angle="248.07" type="car" speed="16.67" pos="0.00" lane="e4_1" slope="0.00"/>
        <vehicle id="car5" x="-33.07" y="31.06" angle="226.47" type="car" speed="6.67" pos="16.50" lane="e4_1" slope="0.00"/>
        <vehicle id="bus6" x="-35.40" y="33.25" angle="226.47" type="bus" speed="6.67" pos="16.50" lane="e4_0" slope="0.00"/>
        <vehicle id="bus7" x="-45.16" y="17.88" angle="204.87" type="bus" speed="6.67" pos="11.00" lane="e5_0" slope="0.00"/>
        <vehicle id="bus8" x="-47.04" y="12.08" angle="197.67" type="bus" speed="0.00" pos="16.50" lane="e5_0" slope="0.00"/>
        <vehicle id="car9" x="-42.18" y="16.70" angle="204.87" type="car" speed="6.67" pos="11.00" lane="e5_1" slope="0.00"/>
        <vehicle id="car10" x="-42.18" y="-16.70" angle="161.67" type="car" speed="10.00" pos="16.50" lane="e6_1" slope="0.00"/>
        <vehicle id="bus11" x="-39.29" y="-28.55" angle="147.27" type="bus" speed="6.67" pos="5.50" lane="e7_0" slope="0.00"/>
        <vehicle id="car12" x="2.85" y="-45.28" angle="89.67" type="car" speed="16.67" pos="5.50" lane="e9_1" slope="0.00"/>
        <vehicle id="bus13" x="-35.40" y="-33.25" angle="140.07" type="bus" speed="0.00" pos="11.00" lane="e7_0" slope="0.00"/>
        <vehicle id="car14" x="9.10" y="-47.71" angle="82.47" type="car" speed="13.33" pos="11.00" lane="e9_0" slope="0.00"/>
        <vehicle id="car15" x="36.70" y="-26.67" angle="39.27" type="car" speed="16.67" pos="0.00" lane="e11_1" slope="0.00"/>
        <vehicle id="bus16" x="47.04" y="-12.08" angle="17.67" type="bus" speed="16.67" pos="16.50" lane="e11_0" slope="0.00"/>
        <vehicle id="car17" x="45.01" y="-5.69" angle="10.47" type="car" speed="10.00" pos="22.00" lane="e11_1" slope="0.00"/>
        <vehicle id="bus18" x="48.18" y="-6.09" angle="10.47" type="bus" speed="0.00" pos="22.00" lane="e11_0" slope="0.00"/>
        <vehicle id="car19" x="45.37" y="0.00" angle="3.27" type="car" speed="0.00" pos="0.00" lane="e0_1" slope="0.00"/>
    </timestep>
    <timestep time="6.60">
        <vehicle id="bus0" x="45.16" y="17.88" angle="341.67" type="bus" speed="6.67" pos="16.50" lane="e0_0" slope="0.00"/>
        <vehicle id="bus1" x="42.56" y="23.40" angle="334.47" type="bus" speed="0.00" pos="0.00" lane="e1_0" slope="0.00"/>
        <vehicle id="car2" x="28.92" y="34.96" angle="312.87" type="car" speed="10.00" pos="16.50" lane="e1_1" slope="0.00"/>
        <vehicle id="bus3" x="-30.96" y="37.42" angle="233.67" type="bus" speed="6.67" pos="11.00" lane="e4_0" slope="0.00"/>
        <vehicle id="car4" x="-24.31" y="38.31" angle="240.87" type="car" speed="3.33" pos="5.50" lane="e4_1" slope="0.00"/>
        <vehicle id="car5" x="-39.76" y="21.86" angle="212.07" type="car" speed="6.67" pos="5.50" lane="e5_1" slope="0.00"/>
        <vehicle id="bus6" x="-35.40" y="33.25" angle="226.47" type="bus" speed="0.00" pos="16.50" lane="e4_0" slope="0.00"/>
        <vehicle id="bus7" x="-45.16" y="17.88" angle="204.87" type="bus" speed="0.00" pos="11.00" lane="e5_0" slope="0.00"/>
        <vehicle id="bus8" x="-48.18" y="6.09" angle="190.47" type="bus" speed="3.33" pos="22.00" lane="e5_0" slope="0.00"/>
        <vehicle id="car9" x="-45.01" y="5.69" angle="190.47" type="car" speed="6.67" pos="22.00" lane="e5_1" slope="0.00"/>
        <vehicle id="car10" x="-33.07" y="-31.06" angle="140.07" type="car" speed="10.00" pos="11.00" lane="e7_1" slope="0.00"/>
        <vehicle id="bus11" x="-39.29" y="-28.55" angle="147.27" type="bus" speed="0.00" pos="5.50" lane="e7_0" slope="0.00"/>
        <vehicle id="car12" x="28.92" y="-34.96" angle="53.67" type="car" speed="16.67" pos="11.00" lane="e10_1" slope="0.00"/>
        <vehicle id="bus13" x="-35.40" y="-33.25" angle="140.07" type="bus" speed="0.00" pos="11.00" lane="e7_0" slope="0.00"/>
        <vehicle id="car14" x="35.40" y="-33.25" angle="46.47" type="car" speed="16.67" pos="16.50" lane="e10_0" slope="0.00"/>
        <vehicle id="car15" x="43.94" y="-11.28" angle="17.67" type="car" speed="10.00" pos="16.50" lane="e11_1" slope="0.00"/>
        <vehicle id="bus16" x="47.04" y="-12.08" angle="17.67" type="bus" speed="0.00" pos="16.50" lane="e11_0" slope="0.00"/>
        <vehicle id="car17" x="45.01" y="-5.69" angle="10.47" type="car" speed="0.00" pos="22.00" lane="e11_1" slope="0.00"/>
        <vehicle id="bus18" x="48.18" y="-6.09" angle="10.47" type="bus" speed="0.00" pos="22.00" lane="e11_0" slope="0.00"/>
        <vehicle id="car19" x="45.01" y="5.69" angle="356.07" type="car" speed="3.33" pos="5.50" lane="e0_1" slope="0.00"/>
    </timestep>
</fcd-export>
