<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO's own public transport, fine pass (written by
     sumo-native-alpha-star-fine.sh, which explains it): rho = 0.2, f_B = 1,
     one lane, L = 500, window 1000 + 3000, pickup = sumo, Krauss, SUMO step
     0.55 s, stops every d = 2 cells. log10 alpha from -38/12 to -29/12
     every 1/12 decade (placed from sumo-native-alpha-star-coarse.xml).
     REDUCED: 4 trials. -->
<busca-scenario name="sumo-native-alpha-star-fine-0.2" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.2"/>
  <param key="stop_spacing" value="2"/>
  <sweep key="alpha" values="10^-3.166666667 10^-3.083333333 10^-3 10^-2.916666667 10^-2.833333333 10^-2.75 10^-2.666666667 10^-2.583333333 10^-2.5 10^-2.416666667"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
