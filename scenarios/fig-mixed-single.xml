<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Single lane speed vs. density" (fig:fundamental), its
     mixed-traffic part (Sec. 3.1, "For the case of mixed traffic ...
     alpha = 10^-3"): flow q and mean speed vs density rho at alpha = 10^-3
     for several bus fractions f_B; the platooned -> non-platooned crossover
     moves to lower densities as f_B grows.
     Plot: x = density_requested, y = flow (or speed), one series per
     bus_fraction, mean over 50 trials.
     The paper does not list the f_B values of this panel: 0.03 (its
     Manila-inspired value), 0.1, 0.25, 0.5, 0.75 and 1 here. L = 500 (the
     paper does not say; see fig-fundamental-single.xml). -->
<busca-scenario name="fig-mixed-single" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="alpha" value="0.001"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0.03 0.1 0.25 0.5 0.75 1"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
