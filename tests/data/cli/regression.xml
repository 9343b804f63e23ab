<?xml version="1.0"?>
<!-- Stored answers (tests/data/cli/regression.csv) for `busca run`: two
     lanes, mixed traffic, capacity, dwell and stop spacing together.
     Regenerate only when a change of results is intended:
       busca run tests/data/cli/regression.xml -o tests/data/cli/regression.csv -->
<busca-scenario name="regression" seed="2020" trials="3">
  <param key="cells" value="300"/>
  <param key="lanes" value="2"/>
  <param key="density" value="0.25"/>
  <param key="bus_fraction" value="0.4"/>
  <param key="alpha" value="0.05"/>
  <param key="stop_spacing" value="3"/>
  <param key="capacity" value="25"/>
  <param key="dwell" value="2"/>
  <param key="transient" value="500"/>
  <param key="steps" value="1000"/>
</busca-scenario>
