<?xml version="1.0" encoding="UTF-8"?>
<!-- Paper figure "Multi-lane fundamental diagram" (fig:fd_multi_alpha left,
     Sec. 3.2): two lanes, buses only in lane 1 (beside the sidewalk), cars
     in both and changing lanes (p_l = 1); flow q vs density for
     alpha = 10^-3, 10^-2, 10^-1 (three regions for alpha >= 10^-1:
     rho < 0.12, 0.12 < rho < 0.66, rho > 0.66), and f_B = 0 (no buses) as
     the baseline.
     Plot: x = density_requested, y = flow (flow_lane1 / flow_lane2 for the
     lanes apart), one series per (bus_fraction, alpha), mean over 50
     trials. rho is vehicles per cell of the whole road (n = rho L N).
     The paper does not state f_B for two lanes: 0.5 here, the largest
     allowed (f_B <= 1/N), i.e. as many buses as lane-1 cells would hold at
     f_B = 1 on one lane. L = 500 (not stated; see
     fig-fundamental-single.xml). The space-time panel (rho = 0.3,
     alpha = 10^-1) is a single `busca run`, not a sweep. -->
<busca-scenario name="fig-multilane" seed="1" trials="50">
  <param key="cells" value="500"/>
  <param key="lanes" value="2"/>
  <param key="p_lane" value="1"/>
  <param key="transient" value="3000"/>
  <param key="steps" value="3000"/>
  <sweep key="bus_fraction" values="0 0.5"/>
  <sweep key="alpha" values="0.001 0.01 0.1"/>
  <sweep key="density" from="0.02" to="0.98" step="0.02"/>
</busca-scenario>
