<?xml version="1.0" encoding="UTF-8"?>
<!-- written by make.py: bus stops of busca's Adlershof scenario -->
<additional>
  <busStop id="s01_ErnstRuskaUfer" lane="-578917008_1" startPos="96.25" endPos="116.25" name="Ernst-Ruska-Ufer" lines="1"/>
  <busStop id="s02_ErnstRuskaUfer" lane="-318210371#1_1" startPos="232.62" endPos="252.62" name="Ernst-Ruska-Ufer" lines="1"/>
  <busStop id="s03_Magnusstrasse" lane="-147859765#5_1" startPos="5.00" endPos="25.00" name="Magnusstraße" lines="1"/>
  <busStop id="s04_Rutherfordstrasse" lane="-81096582#0_0" startPos="9.43" endPos="29.43" name="Rutherfordstraße" lines="1"/>
  <busStop id="s05_RudowerChaussee" lane="143308542#3_1" startPos="14.85" endPos="34.85" name="Rudower Chaussee" lines="1"/>
  <busStop id="s06_RudowerChaussee" lane="143308542#8_1" startPos="106.86" endPos="126.86" name="Rudower Chaussee" lines="1"/>
  <busStop id="s07_RudowerChaussee" lane="143308552#1_1" startPos="56.57" endPos="76.57" name="Rudower Chaussee" lines="1 2"/>
  <busStop id="s08_RudowerChaussee" lane="52036180#1_1" startPos="35.47" endPos="55.47" name="Rudower Chaussee" lines="1 2"/>
  <busStop id="s09_GrossBerlinerDamm" lane="70130339#0_1" startPos="120.44" endPos="140.44" name="Groß-Berliner Damm" lines="2"/>
  <busStop id="s10_GrossBerlinerDamm" lane="-318210378#5_1" startPos="6.60" endPos="26.60" name="Groß-Berliner Damm" lines="2"/>
</additional>
