<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "bus waiting times" (fig:bus_waiting a, Sec. 3.1, "From
     no-waiting to waiting for passengers"): fundamental diagram for bus
     dwell times T_wait = 1, 2, 4, 8; longer waits slow the platoon to
     v = 1/(T_wait + 1) and shift the crossover to higher densities.
     Plot: x = density_requested, y = speed (or flow), one series per dwell,
     mean over 50 trials.
     The paper does not give alpha, f_B or the T_wait values of this panel:
     f_B = 1 and alpha = 10^-2 (a rate with a crossover inside the density
     range) here. L = 500 (not stated; see fig-fundamental-single.xml).
     Panel b (alpha* vs rho per T_wait) is fig-dwell-critical.xml. -->
<busca-scenario name="fig-dwell" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="alpha" value="0.01"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="dwell" values="1 2 4 8"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
