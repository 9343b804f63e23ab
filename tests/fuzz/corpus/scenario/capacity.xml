<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "time for buses to reach capacity" (fig:time_to_fill,
     Sec. 3.1, "From infinite to finite bus capacities"): T_cap, the first
     step at whose end every bus is full, vs bus capacity c, for several
     (alpha, rho); T_cap grows linearly with c. The paper's space-time
     example (fig:std_capacity) is f_B = 1, alpha = 10^-1.6, rho = 0.4,
     c = 40, with T_cap ~ 3000.
     Plot: x = capacity, y = t_cap (steps; empty = never within the run),
     one series per (alpha, density_requested), mean over 50 trials.
     The paper does not list its (alpha, rho) combinations or c values:
     alpha = 10^-1.8, 10^-1.6, 10^-1.4, rho = 0.2, 0.4, c = 10 .. 80 here.
     The run is 3000 + 9000 steps (not the usual 3000 + 3000) so that
     T_cap ~ 75 c fits in it for the largest c; T_cap counts from step 1,
     transient included. L = 500 (not stated; see
     fig-fundamental-single.xml). -->
<busca-scenario name="fig-capacity" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="9000"/>
  <sweep key="alpha" log10-from="-1.8" log10-to="-1.4" count="3"/>
  <sweep key="density" values="0.2 0.4"/>
  <sweep key="capacity" values="10 20 30 40 50 60 70 80"/>
</busca-scenario>
