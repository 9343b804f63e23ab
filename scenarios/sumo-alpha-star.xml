<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:lambda_crossovers in SUMO (issue 7, the claims table): speed vs
     alpha at f_B = 1 on one lane, for alpha*(rho) in SUMO's Krauss (this
     file) and IDM (busca sumo ... car-following IDM). busca's controller
     carries the CA's passenger and pickup rules; only the motion is SUMO's.
     rho = 0.4 (the paper's example); alpha on the authors' 1/12-decade grid
     from 10^-4 to 10^-1.5 in steps of 2/12 (16 values, every second point
     of geomspace(1e-4, 1, 49)), the authors' window 1000 + 3000, L = 500,
     4 trials (fewer than the CA's 50: a SUMO realisation costs about 1.7 s
     of CPU here, and the machine was shared by six sessions). Plot:
     x = alpha (log), y = speed; busca analyze crossover. -->
<busca-scenario name="sumo-alpha-star" seed="1" trials="4">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="0.4"/>
  <sweep key="alpha" log10-from="-4" log10-to="-1.5" count="16"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
