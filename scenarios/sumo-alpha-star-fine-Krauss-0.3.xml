<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO, fine pass (written by sumo-alpha-star-fine.sh, which
     explains it): Krauss, rho = 0.3, f_B = 1, one lane, L = 500, window
     1000 + 3000, busca's controller, SUMO step 1.65 s. log10 alpha from
     -41/12 to -28/12 every 1/12 decade (placed from
     sumo-alpha-star-coarse.xml). REDUCED: 4 trials. -->
<busca-scenario name="sumo-alpha-star-fine-Krauss-0.3" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.3"/>
  <sweep key="alpha" values="10^-3.416666667 10^-3.333333333 10^-3.25 10^-3.166666667 10^-3.083333333 10^-3 10^-2.916666667 10^-2.833333333 10^-2.75 10^-2.666666667 10^-2.583333333 10^-2.5 10^-2.416666667 10^-2.333333333"/>
  <param key="model" value="Krauss"/>
</busca-scenario>
