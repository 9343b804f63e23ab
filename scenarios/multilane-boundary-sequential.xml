<?xml version="1.0" encoding="UTF-8"?>
<!-- Probe for fig:fd_multi_alpha's upper boundary (REPRODUCTION.md, two lanes):
     fig-multilane.xml at f_B = 0.5 with the random-sequential update (the
     paper's text; the authors' figures used the parallel update, MODEL.md's
     default), rho = 0.02 ... 0.90, 8 trials (reduced: a probe, not a figure).
     1080 realisations, 3.0e9 vehicle-updates, 62 s of CPU on the loaded
     machine. claims.sh row 20 reads results/ca/multilane-boundary-sequential.csv.gz. -->
<busca-scenario name="multilane-boundary-sequential" seed="1" trials="8">
  <param key="cells" value="500"/>
  <param key="lanes" value="2"/>
  <param key="p_lane" value="1"/>
  <param key="update" value="sequential"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <param key="bus_fraction" value="0.5"/>
  <sweep key="alpha" values="0.001 0.01 0.1"/>
  <sweep key="density" from="0.02" to="0.9" step="0.02"/>
</busca-scenario>
