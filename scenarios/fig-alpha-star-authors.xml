<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Crossover transitions due to arrival rate"
     (fig:lambda_crossovers a and b, Sec. 3.1) on the authors' own grid and
     window, for their alpha* procedure (busca analyze crossover, rule
     authors): alpha = geomspace(1e-4, 1, 49), i.e. log10 alpha from -4 to 0
     in steps of 1/12 decade; T_tau = 1000, T = 3000 (the data behind the
     paper's figures; Table 1 says 3000 + 3000). alpha* at rho = 0.4 on this
     grid is the paper's "10^-1.91" (= 10^(-4 + 25/12)).
     Plot: x = alpha (log), y = speed, one series per density_requested.
     The density grid (0.04 .. 0.64 in steps of 0.04) and f_B = 1 are ours:
     the paper does not list the densities of panel b. L = 500. -->
<busca-scenario name="fig-alpha-star-authors" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <sweep key="density" from="0.04" to="0.64" step="0.04"/>
  <sweep key="alpha" log10-from="-4" log10-to="0" count="49"/>
</busca-scenario>
