<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:time_to_fill / fig:std_capacity in SUMO (issue 7, the claims
     table): T_cap at the paper's example (f_B = 1, L = 500, rho = 0.4,
     alpha = 10^-1.6) for c = 20, 40, 80, in Krauss (this file) and IDM
     (busca sumo ... car-following IDM), busca's controller. 3000 + 9000
     steps as fig-capacity.xml (T_cap counts from step 1); 4 trials (a
     shared machine). -->
<busca-scenario name="sumo-capacity" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="density" value="0.4"/>
  <param key="alpha" value="0.025118864315095794"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="9000"/>
  <sweep key="capacity" values="20 40 80"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
