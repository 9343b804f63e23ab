<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Varied station separation distances" (fig:fd_stations,
     Sec. 3.3), its black dashed lines: the baseline NaSch model with no
     buses (f_B = 0) on the same ring, L = 5120. Without buses neither d nor
     alpha matter, so this is one curve.
     Plot: x = density_requested, y = speed, dashed, mean over 50 trials. -->
<busca-scenario name="fig-periodic-baseline" seed="1" trials="50">
  <param key="cells" value="5120"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="0"/>
  <param key="alpha" value="0"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
