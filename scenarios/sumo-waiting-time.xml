<?xml version="1.0" encoding="UTF-8"?>
<!-- fig:waiting_time / fig:fd_stations in SUMO (issue 7 point 3, the claims
     table): periodic stops with busca's controller (pickup = busca, the CA's
     passenger and pickup rules), Krauss sigma = 0.5, SUMO step 1.65 s,
     f_B = 1. REDUCED: L = 512 instead of the paper's 5120, f_B = 1 only,
     d = 1, 4, 16, 64 (no 256: two stops on L = 512), rho = 0.02 to 0.30 in
     steps of 0.04, 5 trials. The per-stop arrival probability is the
     paper's, alpha = 2 d / 5120 (A = alpha L / d = 2 on L = 5120), so here
     arrivals = A = 2 x 512 / 5120 = 0.2 per step. Window 3000 + 3000
     as fig-waiting-time.xml. Plot: x = density_requested, y = wait_mean_min,
     one series per stop_spacing. -->
<busca-scenario name="sumo-waiting-time" seed="1" trials="5">
  <param key="cells" value="512"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="arrivals" value="0.2"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="stop_spacing" values="1 4 16 64"/>
  <sweep key="density" from="0.02" to="0.3" step="0.04"/>
  <param key="model" value="Krauss"/>
</busca-scenario>
