<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Varied station separation distances, speed vs. density"
     (fig:fd_stations, Sec. 3.3): single lane, L = 5120, stops every d cells
     for d = 1, 4, 16, 64, 256, with the system-wide arrival rate fixed at
     A = alpha L / d = 2 per step (so alpha = 0.1 at d = 256); all buses
     (f_B = 1, panels a, b) and f_B = 0.03 (panel c).
     Plot: x = density_requested, y = speed, one series per stop_spacing,
     one panel per bus_fraction, mean over 50 trials. The dashed NaSch
     baseline (no buses) is fig-periodic-baseline.xml.
     The density grid is Table 1's 0.02 .. 0.98 (the figure's own is not
     stated). fig-waiting-time.xml runs a superset of this grid (its CSV
     also has the speeds): run one or the other. -->
<busca-scenario name="fig-periodic-stops" seed="1" trials="50">
  <param key="cells" value="5120"/>
  <param key="lanes" value="1"/>
  <param key="arrivals" value="2"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0.03 1"/>
  <sweep key="stop_spacing" values="1 4 16 64 256"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
