<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Mean waiting times of passengers" (fig:waiting_time,
     Sec. 3.3): mean passenger waiting time vs density for stop spacings
     d = 1, 4, 16, 64, 256 at A = alpha L / d = 2 per step, L = 5120, for
     f_B = 0.03, 0.25, 0.5 and 1 (the values the text names). Stop spacing
     matters for rho < 0.2 (f_B >= 0.25) and rho < 0.32 (f_B = 0.03); waits
     exceed 30 minutes for d <= 4 at low density.
     Plot: x = density_requested, y = wait_mean_min (minutes; wait_mean in
     steps of 1.65 s), one series per stop_spacing, one panel per
     bus_fraction, mean over 50 trials. Waits of passengers still on the
     sidewalk at the end are censored (still_waiting counts them). The
     paper's code counts one step more per wait (see MODEL.md).
     This grid contains fig-periodic-stops.xml's (f_B = 0.03 and 1): its
     CSV serves both figures. -->
<busca-scenario name="fig-waiting-time" seed="1" trials="50">
  <param key="cells" value="5120"/>
  <param key="lanes" value="1"/>
  <param key="arrivals" value="2"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0.03 0.25 0.5 1"/>
  <sweep key="stop_spacing" values="1 4 16 64 256"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
