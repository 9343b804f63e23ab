<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:time_to_fill / fig:std_capacity in SUMO's own public transport
     (issue 7 point 4, the claims table's SUMO-native column): T_cap at the
     paper's example (f_B = 1, L = 500, rho = 0.4, alpha = 10^-1.6) for
     c = 20, 40, 80, with pickup = sumo (SUMO's persons, busStops, onDemand
     stops, personCapacity = c), Krauss sigma = 0.5, a SUMO step of 0.55 s.
     3000 + 9000 steps as fig-capacity.xml (T_cap counts from step 1).
     pickup = sumo refuses d = 1: stops every d = 2 cells (alpha per stop
     cell, half the CA's arrivals per unit road; a stop keeps its queue).
     3 trials (a 30-minute session on 2 cores). -->
<busca-scenario name="sumo-native-capacity" seed="1" trials="3">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="density" value="0.4"/>
  <param key="alpha" value="0.025118864315095794"/>
  <param key="stop_spacing" value="2"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="9000"/>
  <sweep key="capacity" values="20 40 80"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
