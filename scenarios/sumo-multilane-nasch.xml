<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:fd_multi_alpha in SUMO, the f_B = 0 baseline (no buses, so alpha
     does nothing) of sumo-multilane.xml, with its reductions: two lanes,
     p_lane = 1, L = 250, window 500 + 2000, the rho grid of
     sumo-multilane.xml (14 values, 0.02 ... 0.74), 2 trials; Krauss
     sigma = 0.5 (this file) and IDM (the model flag), SUMO step 1.65 s. -->
<busca-scenario name="sumo-multilane-nasch" seed="1" trials="2">
  <param key="cells" value="250"/>
  <param key="lanes" value="2"/>
  <param key="p_lane" value="1"/>
  <param key="transient" value="500"/>
  <param key="steps" value="2000"/>
  <param key="bus_fraction" value="0"/>
  <param key="alpha" value="0.01"/>
  <sweep key="density" values="0.02 0.04 0.06 0.08 0.1 0.14 0.18 0.26 0.34 0.42 0.5 0.58 0.66 0.74"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
