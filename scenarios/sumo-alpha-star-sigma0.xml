<?xml version="1.0" encoding="UTF-8"?>
<!-- Why SUMO's alpha* is lower (issue 7 point 3, COMPARISON.md): alpha* at
     rho = 0.4 in Krauss with sigma = 0, where the Krauss platoon moves at
     the CA's speed (0.504 against 0.213 with sigma = 0.5; COMPARISON.md,
     "Why the SUMO platoon is slower"). Otherwise as sumo-alpha-star-fine:
     f_B = 1, one lane, L = 500, window 1000 + 3000, busca's controller,
     SUMO step 1.65 s. REDUCED: log10 alpha from -3 to -1.5 every 1/6 decade
     (10 values, every second point of the authors' grid), 4 trials. -->
<busca-scenario name="sumo-alpha-star-sigma0" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.4"/>
  <sweep key="alpha" log10-from="-3" log10-to="-1.5" count="10"/>
  <param key="model" value="Krauss"/>
  <param key="sigma" value="0"/>
</busca-scenario>
