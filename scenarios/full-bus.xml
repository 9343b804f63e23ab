<?xml version="1.0" encoding="UTF-8"?>
<!-- Not a paper figure: what the authors' full-bus rule changes
     (issue 7). MODEL.md (the default, full_bus = ignore): a full bus treats
     the sidewalk as empty. The authors' code (full_bus = brake): a full bus
     still brakes for the nearest waiting passenger ahead but never boards.
     The settings of fig:time_to_fill (f_B = 1, L = 500, alpha = 10^-1.8,
     10^-1.6, 10^-1.4, rho = 0.2, 0.4) at c = 10, 20, 40, 80, in two windows
     of 3000 steps: transient = 0 (steps 1-3000: the buses are filling; the
     waits) and transient = 9000 (steps 9001-12000: after every bus is full,
     T_cap < 9000 here; T_cap counts from step 1, so these rows give it).
     Plot: x = capacity, y = t_cap (transient = 9000) or speed, one series
     per full_bus. -->
<busca-scenario name="full-bus" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="steps" value="3000"/>
  <sweep key="full_bus" values="ignore brake"/>
  <sweep key="transient" values="0 9000"/>
  <sweep key="alpha" log10-from="-1.8" log10-to="-1.4" count="3"/>
  <sweep key="density" values="0.2 0.4"/>
  <sweep key="capacity" values="10 20 40 80"/>
</busca-scenario>
