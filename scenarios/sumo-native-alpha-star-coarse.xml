<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO's own public transport, coarse pass (issue 7
     point 4, the claims table rows 8 and 9, SUMO-native column): speed vs
     alpha at f_B = 1 on one lane with pickup = sumo (SUMO's persons,
     busStops and onDemand stops), Krauss sigma = 0.5, a SUMO step of 0.55 s,
     stops every d = 2 cells (pickup = sumo refuses d = 1), L = 500, the
     authors' window 1000 + 3000, as sumo-native-alpha-star.xml (rho = 0.4).
     Its only purpose is to find where each drop is, for the fine pass
     (sumo-native-alpha-star-fine.xml), so it is REDUCED: 2 trials, alpha
     every 1/4 decade from 10^-3 to 10^-1.25 (8 values; at rho = 0.4 the
     speed is flat from 10^-4 to 10^-2 and drops by 10^-1.67; beyond the
     drop persons pile up by the thousand and a realisation gets dearer),
     rho = 0.2, 0.3, 0.5, 0.6. Run: nice -n 19 busca sweep FILE, jobs 1,
     output sumo-native-alpha-star-coarse-Krauss.csv. STOPPED (CPU) after 36
     of the 64 realisations: rho = 0.2 and 0.3 complete, rho = 0.5 up to
     alpha = 10^-2.75 (flat); rho = 0.5 and 0.6 got wider fine windows
     instead (sumo-native-alpha-star-fine.sh). The committed CSV holds the
     36 rows (the same command resumes the rest). -->
<busca-scenario name="sumo-native-alpha-star-coarse" seed="1" trials="2">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="stop_spacing" value="2"/>
  <sweep key="density" values="0.2 0.3 0.5 0.6"/>
  <sweep key="alpha" log10-from="-3" log10-to="-1.25" count="8"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
