<!-- CA vs SUMO fundamental diagram: single lane, L = 500, all cars (f_B = 0)
     and all buses (f_B = 1), alpha = 0.01. The same file runs the CA
     (busca sweep, which ignores <sumo>) and SUMO (busca sumo, one
     car-following model per run: the flag for IDM overrides the file).
     See scenarios/COMPARISON.md. -->
<busca-scenario name="sumo-fundamental" seed="1" trials="5">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="alpha" value="0.01"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="2000"/>
  <sweep key="bus_fraction" values="0 1"/>
  <sweep key="density" from="0.05" to="0.85" step="0.1"/>
  <sumo car_following="Krauss"/>
</busca-scenario>
