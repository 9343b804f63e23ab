<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:fd_multi_alpha in SUMO (issue 7 point 3, the claims table rows 19
     and 20): the two-lane fundamental diagram with busca's controller
     (pickup = busca), SUMO step 1.65 s, Krauss sigma = 0.5 (this file) and
     IDM (busca sweep FILE with the model flag IDM). The CA's setting of
     fig-multilane.xml: 2 lanes, buses only in lane 1 (SUMO lane 0, the only
     bus lane), cars in both and changing lanes (p_lane = 1: SUMO's LC2013),
     f_B = 0.5 (ours: the paper does not state f_B), alpha = 10^-3, 10^-2,
     10^-1; the f_B = 0 baseline is sumo-multilane-nasch.xml. REDUCED (a
     SUMO two-lane realisation costs about 4 times a one-lane one per
     vehicle, and the machine was shared by six sessions): L = 250 instead
     of 500, a window of 500 + 2000 steps instead of 3000 + 3000, rho =
     0.02 ... 0.1 in steps of 0.02, then 0.14, 0.18, then to 0.74 in steps
     of 0.08 (14 values of the CA's 0.02 grid; no 0.82 ... 0.98), 2 trials.
     The CA's rows of the same grid: busca sweep FILE (which ignores the
     sumo element) with 50 trials. Plot: x = density_requested, y = flow
     or speed_bus, one series per (bus_fraction, alpha). -->
<busca-scenario name="sumo-multilane" seed="1" trials="2">
  <param key="cells" value="250"/>
  <param key="lanes" value="2"/>
  <param key="p_lane" value="1"/>
  <param key="transient" value="500"/>
  <param key="steps" value="2000"/>
  <param key="bus_fraction" value="0.5"/>
  <sweep key="alpha" values="0.001 0.01 0.1"/>
  <sweep key="density" values="0.02 0.04 0.06 0.08 0.1 0.14 0.18 0.26 0.34 0.42 0.5 0.58 0.66 0.74"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
