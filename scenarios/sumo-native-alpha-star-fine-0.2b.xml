<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO's own public transport, fine pass (written by
     sumo-native-alpha-star-fine.sh, which explains it): rho = 0.2, f_B = 1,
     one lane, L = 500, window 1000 + 3000, pickup = sumo, Krauss, SUMO step
     0.55 s, stops every d = 2 cells. log10 alpha from -28/12 to -25/12
     every 1/12 decade (placed from sumo-native-alpha-star-coarse.xml).
     REDUCED: 4 trials. -->
<busca-scenario name="sumo-native-alpha-star-fine-0.2b" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.2"/>
  <param key="stop_spacing" value="2"/>
  <sweep key="alpha" values="10^-2.333333333 10^-2.25 10^-2.166666667 10^-2.083333333"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
