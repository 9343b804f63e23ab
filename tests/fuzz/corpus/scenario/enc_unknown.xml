<?xml version="1.0" encoding="NOPE-9"?>
<busca-scenario seed="1" trials="2">
  <param key="cells" value="100"/>
</busca-scenario>
