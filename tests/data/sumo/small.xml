<!-- A short coupled run: 200 cells, two lanes, mixed traffic, IDM. -->
<busca-scenario name="sumo-small" seed="3" trials="2">
  <param key="cells" value="200"/>
  <param key="lanes" value="2"/>
  <param key="density" value="0.2"/>
  <param key="bus_fraction" value="0.25"/>
  <param key="alpha" value="0.05"/>
  <param key="transient" value="20"/>
  <param key="steps" value="60"/>
  <sumo car_following="IDM" sigma="0.2" step_length="0.55"/>
</busca-scenario>
