<?xml version="1.0"?>
<busca-scenario name="bad">
  <param key="cells" value="500"/>
  <param key="density" value="1.7"/>
</busca-scenario>
