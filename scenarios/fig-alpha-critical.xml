<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Crossover transitions due to arrival rate"
     (fig:lambda_crossovers b, Sec. 3.1): the critical arrival rate alpha*
     vs density for several bus fractions; alpha* ~ exp(rho + c) up to
     rho = 0.56.
     Derived, not plotted directly: for each (bus_fraction, density) find
     alpha* as the alpha of the steepest drop of the mean speed over the
     alpha axis (mean of 50 trials); plot log10 alpha* vs density_requested,
     one series per bus_fraction.
     The paper does not list the densities or f_B values: rho 0.04 .. 0.64
     in steps of 0.04 and f_B = 0.25, 0.5, 1 here; log10 alpha from -3.5 to
     -0.5 in steps of 0.05 so that alpha* stays inside the axis for mixed
     traffic. L = 500 (not stated; see fig-fundamental-single.xml). -->
<busca-scenario name="fig-alpha-critical" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0.25 0.5 1"/>
  <sweep key="density" from="0.04" to="0.64" step="0.04"/>
  <sweep key="alpha" log10-from="-3.5" log10-to="-0.5" count="61"/>
</busca-scenario>
