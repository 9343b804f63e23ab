#!/bin/sh
# alpha*(rho) in SUMO's own public transport, the fine pass (issue 7 point 4; CLAIMS.md
# rows 8-9, SUMO-native column): writes scenarios/sumo-native-alpha-star-fine-R.xml
# (density R) from the table below and, with DIR, runs them and joins their rows into
# DIR/sumo/sumo-native-alpha-star-fine-Krauss.csv.
#
#   sh scenarios/sumo-native-alpha-star-fine.sh [DIR]
#
# Speed vs alpha at f_B = 1, one lane, L = 500, the authors' window 1000 + 3000,
# pickup = sumo (SUMO's persons, busStops and onDemand stops), Krauss sigma = 0.5, SUMO
# step 0.55 s, stops every d = 2 cells (pickup = sumo refuses d = 1), as
# sumo-native-alpha-star.xml (rho = 0.4, the 1/6-decade grid). Each R has its own alpha
# window, placed from the coarse pass (sumo-native-alpha-star-coarse.xml, 1/4 decade,
# 2 trials) to cover the first drop of its mean speed and a plateau point or two on each
# side: log10 alpha from LO/12 to HI/12 in steps of 1/12 decade, the authors' grid, so
# both rules apply. REDUCED: 4 trials per point, no rho = 0.6 (TRIALS=... sets the
# default; a realisation here costs 3-12 s of CPU, more once persons pile up, and the
# machine was shared by the lead's long runs and five sessions).
# Environment: BUSCA (default ./build/src/cli/busca); runs at nice 19 with --jobs 2.
set -eu
S=$(dirname "$0")
B=${BUSCA:-./build/src/cli/busca}
TRIALS=${TRIALS:-4}
# rho LO HI [TRIALS [TAG]]   (log10 alpha, in 12ths of a decade; TAG names a second file
# for the same rho: rho = 0.2's drop went on past its first window, so -28..-25 were added)
TABLE='0.2 -38 -29 4
0.2 -28 -25 4 b
0.3 -29 -21
0.5 -24 -16'
# rho = 0.6 (-23 -15 3) was started and stopped after 4 of its 27 realisations (about 20 s
# of CPU each on the loaded machine, too dear for the session): not in the CSV
[ -n "${FINE_TABLE:-}" ] && TABLE=$FINE_TABLE
echo "$TABLE" | while read -r r lo hi nt tag; do
  [ -n "$r" ] || continue
  nt=${nt:-$TRIALS}
  v=""; k=$lo
  while [ "$k" -le "$hi" ]; do
    v="$v $(awk -v k="$k" 'BEGIN { printf "10^%.10g", k / 12 }')"
    k=$((k + 1))
  done
  f=$S/sumo-native-alpha-star-fine-$r${tag:-}.xml
  cat >"$f" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO's own public transport, fine pass (written by
     sumo-native-alpha-star-fine.sh, which explains it): rho = $r, f_B = 1,
     one lane, L = 500, window 1000 + 3000, pickup = sumo, Krauss, SUMO step
     0.55 s, stops every d = 2 cells. log10 alpha from $lo/12 to $hi/12
     every 1/12 decade (placed from sumo-native-alpha-star-coarse.xml).
     REDUCED: $nt trials. -->
<busca-scenario name="sumo-native-alpha-star-fine-$r${tag:-}" seed="1" trials="$nt">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="$r"/>
  <param key="stop_spacing" value="2"/>
  <sweep key="alpha" values="${v# }"/>
  <param key="model" value="Krauss"/>
  <param key="step_length" value="0.55"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
XML
  echo "$f"
done
[ $# -ge 1 ] || exit 0
D=$1
mkdir -p "$D/sumo/native-fine"
echo "$TABLE" | while read -r r lo hi nt tag; do
  [ -n "$r" ] || continue
  nice -n 19 "$B" sweep "$S/sumo-native-alpha-star-fine-$r${tag:-}.xml" --jobs 2 -o "$D/sumo/native-fine/fine-$r${tag:-}.csv"
done
# join: one header, then every file's rows, in the table's order
first=1
for r in $(echo "$TABLE" | awk '{ print $1 $5 }'); do
  if [ $first = 1 ]; then cat "$D/sumo/native-fine/fine-$r.csv"; first=0; else tail -n +2 "$D/sumo/native-fine/fine-$r.csv"; fi
done >"$D/sumo/sumo-native-alpha-star-fine-Krauss.csv"
