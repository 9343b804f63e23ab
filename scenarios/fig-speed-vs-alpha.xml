<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Crossover transitions due to arrival rate"
     (fig:lambda_crossovers a, Sec. 3.1): mean speed vs passenger arrival
     rate alpha (log x axis) at fixed densities, f_B = 1. Sudden drops of
     the speed mark the crossover from non-platooned to platooned flow at
     alpha*(rho) (about 10^-1.91 at rho = 0.4); no clear transition for
     rho >= 0.6.
     Plot: x = alpha (log10), y = speed, one series per density_requested,
     mean over 50 trials.
     log10 alpha from -3 to -1 in steps of 0.05 (41 values) resolves
     alpha* to a twentieth of a decade; densities 0.1 .. 0.7 (the paper
     names 0.4, 0.56 and >= 0.6; the exact set is not given). L = 500 (not
     stated in the paper; see fig-fundamental-single.xml). -->
<busca-scenario name="fig-speed-vs-alpha" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="density" values="0.1 0.2 0.3 0.4 0.5 0.6 0.7"/>
  <sweep key="alpha" log10-from="-3" log10-to="-1" count="41"/>
</busca-scenario>
