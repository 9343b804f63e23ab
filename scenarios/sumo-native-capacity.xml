<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:time_to_fill / fig:std_capacity in SUMO's own public transport
     (issue 7 point 4, the claims table's SUMO-native column): T_cap at the
     paper's example (f_B = 1, L = 500, rho = 0.4, alpha = 10^-1.6) for
     c = 10, 20, 30, 40, 60, 80, with pickup = sumo (SUMO's persons, busStops, onDemand
     stops, personCapacity = c), Krauss sigma = 0.5, a SUMO step of 0.55 s.
     REDUCED: 1000 + 3000 steps (fig-capacity.xml has 3000 + 9000; T_cap
     counts from step 1, so a trial whose buses are not all full by step
     4000 has no T_cap): at this alpha SUMO's persons pile up (the overload
     of sumo-native-alpha-star.xml), a worker grew to 1 GB and a 12000-step
     realisation had not finished after 3 min of CPU.
     pickup = sumo refuses d = 1: stops every d = 2 cells (alpha per stop
     cell, half the CA's arrivals per unit road; a stop keeps its queue).
     2 trials (a 30-minute session on 2 cores). -->
<busca-scenario name="sumo-native-capacity" seed="1" trials="2">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="density" value="0.4"/>
  <param key="alpha" value="0.025118864315095794"/>
  <param key="stop_spacing" value="2"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <sweep key="capacity" values="10 20 30 40 60 80"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
