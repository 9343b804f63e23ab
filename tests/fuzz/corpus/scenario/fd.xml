<?xml version="1.0" encoding="UTF-8"?>
<!-- Fundamental diagram sweep used by test_io (scenario_values). -->
<busca-scenario name="fd-single-lane" seed="7" trials="50">
  <param key="cells" value="500"/>
  <param key="transient" value="3000"/>
  <sweep key="bus_fraction" values="0 1"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
  <sweep key="alpha" log10-from="-3" log10-to="-1" count="21"/>
  <sumo car_following="IDM" sigma="0.5" step_length="0.825"/>
</busca-scenario>
