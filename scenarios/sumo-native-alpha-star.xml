<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:lambda_crossovers in SUMO's own public transport (issue 7 point 4,
     the claims table's SUMO-native column): speed vs alpha at f_B = 1 on one
     lane, rho = 0.4, with pickup = sumo (SUMO's persons, busStops and
     onDemand stops), Krauss sigma = 0.5, a SUMO step of 0.55 s (3 SUMO steps
     per CA step; at 1.65 s SUMO's buses brake for empty onDemand stops,
     COMPARISON.md). The alpha grid of sumo-alpha-star.xml (every second point
     of geomspace(1e-4, 1, 49), 10^-4 to 10^-1.5, 16 values), the authors'
     window 1000 + 3000, L = 500. Differences from the CA's alpha* problem:
     pickup = sumo refuses d = 1, so stops are every d = 2 cells (alpha per
     stop cell and CA step, so half the CA's arrivals per unit road), and
     SUMO's stops hold queues. Trials: as many as fitted in about 10 minutes
     on 2 cores (CLAIMS.md gives the number). -->
<busca-scenario name="sumo-native-alpha-star" seed="1" trials="6">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.4"/>
  <param key="stop_spacing" value="2"/>
  <sweep key="alpha" log10-from="-4" log10-to="-1.5" count="16"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
