<?xml version="1.0" encoding="UTF-8"?>
<!-- default.xml: one small, fast realisation of the paper's single-lane
     all-bus system (Dailisan & Lim 2020, Sec. 3.1): L = 500, rho = 0.2,
     f_B = 1, alpha = 0.01, transient 3000 and 3000 measured steps, 1 trial.
     Usage: busca sweep scenarios/default.xml -o default.csv -->
<busca-scenario name="default" seed="1" trials="1">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="density" value="0.2"/>
  <param key="bus_fraction" value="1"/>
  <param key="alpha" value="0.01"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
</busca-scenario>
