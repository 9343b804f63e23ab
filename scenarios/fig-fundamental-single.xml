<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Single lane speed vs. density" (fig:fundamental, Sec. 3.1):
     fundamental diagram of the single-lane road, flow q (and mean speed
     q/rho) vs density rho, for f_B = 1 with alpha = 10^-3, 10^-2, 10^-1 and
     the plain NaSch model f_B = 0 (alpha has no effect there: its three
     alpha values are three copies of the same curve, kept so that the grid
     is a plain product).
     Plot: x = density_requested (or the realised `density`), y = flow,
     one series per (bus_fraction, alpha), mean over the 50 trials.
     L: the paper does not say which L this figure uses; Table 1 lists 500
     and 5120 and only Sec. 3.3 says 5120, so 500 here. T_tau = T = 3000 and
     50 trials as Table 1 / Sec. 2. -->
<busca-scenario name="fig-fundamental-single" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0 1"/>
  <sweep key="alpha" values="0.001 0.01 0.1"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
