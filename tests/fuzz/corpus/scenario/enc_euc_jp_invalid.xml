<?xml version="1.0" encoding="EUC-JP"?>
<busca-scenario seed="1" trials="2">
  <param key="cells" value="100"/>
  <!-- ÿÿ -->
</busca-scenario>
