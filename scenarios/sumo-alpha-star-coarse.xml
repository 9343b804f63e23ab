<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO, coarse pass (issue 7 point 3, the claims table
     rows 8 and 9): speed vs alpha at f_B = 1 on one lane, busca's
     controller (pickup = busca), SUMO step 1.65 s, Krauss sigma = 0.5 (this
     file) and IDM (busca sweep FILE with the model flag IDM). Its only purpose is to
     find where each crossover is, for the fine pass
     (sumo-alpha-star-fine-*.xml), so it is REDUCED: 2 trials, alpha every
     1/4 decade from 10^-5 to 10^-0.5 (19 values), rho = 0.2 ... 0.6 in
     steps of 0.1. The authors' window 1000 + 3000, L = 500, as
     sumo-alpha-star.xml. Run: nice -n 19 busca sweep FILE (model M)
     jobs 2, output sumo-alpha-star-coarse-M.csv. -->
<busca-scenario name="sumo-alpha-star-coarse" seed="1" trials="2">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <sweep key="density" values="0.2 0.3 0.4 0.5 0.6"/>
  <sweep key="alpha" log10-from="-5" log10-to="-0.5" count="19"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
