<?xml version="1.0"?>
<!-- a tiny grid for the CLI tests: 3 densities x 2 alphas x 2 trials -->
<busca-scenario name="small" seed="7" trials="2">
  <param key="cells" value="200"/>
  <param key="transient" value="200"/>
  <param key="steps" value="300"/>
  <sweep key="density" values="0.1 0.3 0.6"/>
  <sweep key="alpha" log10-from="-2" log10-to="-1" count="2"/>
</busca-scenario>
