<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "bus waiting times" (fig:bus_waiting b, Sec. 3.1): the
     critical arrival rate alpha* vs density for several dwell times
     T_wait; a longer T_wait changes the slope of log alpha* vs rho.
     Derived: for each (dwell, density) take alpha* where the mean speed
     (mean of 50 trials) drops most steeply along the alpha axis; plot
     log10 alpha* vs density_requested, one series per dwell.
     Not given by the paper: f_B = 1, T_wait = 1, 2, 4, 8, rho 0.1 .. 0.6,
     log10 alpha -4 .. -1 in steps of 0.05 (longer dwells platoon at lower
     alpha). L = 500 (not stated; see fig-fundamental-single.xml). -->
<busca-scenario name="fig-dwell-critical" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="dwell" values="1 2 4 8"/>
  <sweep key="density" values="0.1 0.2 0.3 0.4 0.5 0.6"/>
  <sweep key="alpha" log10-from="-4" log10-to="-1" count="61"/>
</busca-scenario>
