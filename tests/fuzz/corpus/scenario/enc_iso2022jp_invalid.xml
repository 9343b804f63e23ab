<?xml version="1.0" encoding="ISO-2022-JP"?>
<busca-scenario seed="1" trials="2">
  <param key="cells" value="100"/>
  <!-- $Bÿþ€ -->
</busca-scenario>
