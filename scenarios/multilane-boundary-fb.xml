<?xml version="1.0" encoding="UTF-8"?>
<!-- Probe for fig:fd_multi_alpha's upper boundary (REPRODUCTION.md, two lanes):
     fig-multilane.xml's setting (two lanes, p_l = 1, L = 500, 3000 + 3000) at
     the two smaller bus fractions f_B = 0.1 and 0.25 (the paper does not state
     f_B; fig-multilane.xml uses 0.5), alpha = 10^-2 (the reference branch) and
     10^-1, rho = 0.30 ... 0.90, 8 trials (reduced: a probe, not a figure).
     992 realisations, 3.6e9 vehicle-updates, 45 s of CPU on the loaded machine.
     claims.sh row 20 reads results/ca/multilane-boundary-fb.csv.gz. -->
<busca-scenario name="multilane-boundary-fb" seed="1" trials="8">
  <param key="cells" value="500"/>
  <param key="lanes" value="2"/>
  <param key="p_lane" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0.1 0.25"/>
  <sweep key="alpha" values="0.01 0.1"/>
  <sweep key="density" from="0.3" to="0.9" step="0.02"/>
</busca-scenario>
