<!-- A 2x2 SUMO grid: two densities, two bus fractions. -->
<busca-scenario name="sumo-grid" seed="5" trials="2">
  <param key="cells" value="150"/>
  <param key="alpha" value="0.05"/>
  <param key="transient" value="20"/>
  <param key="steps" value="80"/>
  <sweep key="density" values="0.1 0.3"/>
  <sweep key="bus_fraction" values="0 1"/>
  <sumo car_following="Krauss" sigma="0.5"/>
</busca-scenario>
