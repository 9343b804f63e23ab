<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:waiting_time / fig:fd_stations in SUMO's own public transport
     (issue 7 point 4, the claims table's SUMO-native column, rows 21-24):
     the problem of sumo-waiting-time.xml with pickup = sumo (SUMO's persons,
     busStops and onDemand stops), Krauss sigma = 0.5, a SUMO step of 0.55 s
     (3 SUMO steps per CA step, as the other sumo-native files). REDUCED as
     sumo-waiting-time.xml: L = 512 instead of 5120, f_B = 1 only, window
     3000 + 3000, rho = 0.02 to 0.30 in steps of 0.04, arrivals A = 0.2 per
     step (the paper's per-stop rate alpha = 2 d / 5120). Stop spacings
     d = 2, 4, 16, 64: pickup = sumo refuses d = 1 (a stop at every cell), so
     d = 2 stands in for it. 5 trials, as sumo-waiting-time.xml (one
     realisation costs 0.8 s CPU at rho = 0.02 and 10 s at 0.3, d = 2). -->
<busca-scenario name="sumo-native-waiting-time" seed="1" trials="5">
  <param key="cells" value="512"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="arrivals" value="0.2"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="stop_spacing" values="2 4 16 64"/>
  <sweep key="density" from="0.02" to="0.3" step="0.04"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
