#!/bin/sh
# alpha*(rho) in SUMO, the fine pass (issue 7 point 3; CLAIMS.md rows 6, 8, 9):
# writes scenarios/sumo-alpha-star-fine-M-R.xml (model M, density R) from the table
# below and, with DIR, runs them and joins each model's rows into
# DIR/sumo/sumo-alpha-star-fine-M.csv.
#
#   sh scenarios/sumo-alpha-star-fine.sh [DIR]
#
# Speed vs alpha at f_B = 1, one lane, L = 500, the authors' window 1000 + 3000,
# busca's controller, SUMO step 1.65 s, Krauss sigma = 0.5 / IDM. Each (M, R) has its
# own alpha window, placed from the coarse pass (scenarios/sumo-alpha-star-coarse.xml,
# 1/4 decade, 2 trials) to cover the drop of its mean speed and 2/12 decade of each
# plateau: log10 alpha from LO/12 to HI/12 in steps of 1/12 decade, the authors' grid
# (geomspace(1e-4, 1, 49) continued), so both rules apply. REDUCED: 4 trials per point
# for Krauss, 3 for IDM (TRIALS=... sets the default; a SUMO realisation here costs
# 1-3 s of CPU, and the machine was shared
# by six sessions). Within one realisation near alpha* the platoon forms at a random
# time in the window, so a trial's speed there is anywhere between the two plateaus.
# The rows of a model are joined into one CSV (analyses group by density_requested).
# Environment: BUSCA (default ./build/src/cli/busca); runs at nice 19 with --jobs 2.
set -eu
S=$(dirname "$0")
B=${BUSCA:-./build/src/cli/busca}
TRIALS=${TRIALS:-4}
# model rho LO HI [TRIALS]   (log10 alpha, in 12ths of a decade; IDM: 3 trials, for time)
TABLE='Krauss 0.2 -44 -33
Krauss 0.3 -41 -28
Krauss 0.4 -38 -25
Krauss 0.5 -32 -22
Krauss 0.6 -29 -19
IDM 0.2 -46 -35 3
IDM 0.3 -43 -33 3
IDM 0.4 -41 -31 3
IDM 0.5 -38 -28 3
IDM 0.6 -33 -23 3'
[ -n "${FINE_TABLE:-}" ] && TABLE=$FINE_TABLE
echo "$TABLE" | while read -r m r lo hi nt; do
  [ -n "$m" ] || continue
  nt=${nt:-$TRIALS}
  v=""; k=$lo
  while [ "$k" -le "$hi" ]; do
    v="$v $(awk -v k="$k" 'BEGIN { printf "10^%.10g", k / 12 }')"
    k=$((k + 1))
  done
  f=$S/sumo-alpha-star-fine-$m-$r.xml
  cat >"$f" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- alpha*(rho) in SUMO, fine pass (written by sumo-alpha-star-fine.sh, which
     explains it): $m, rho = $r, f_B = 1, one lane, L = 500, window
     1000 + 3000, busca's controller, SUMO step 1.65 s. log10 alpha from
     $lo/12 to $hi/12 every 1/12 decade (placed from
     sumo-alpha-star-coarse.xml). REDUCED: $nt trials. -->
<busca-scenario name="sumo-alpha-star-fine-$m-$r" seed="1" trials="$nt">
  <param key="cells" value="500"/>
  <param key="lanes" value="1"/>
  <param key="bus_fraction" value="1"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <param key="density" value="$r"/>
  <sweep key="alpha" values="${v# }"/>
  <param key="model" value="$m"/>
</busca-scenario>
XML
  echo "$f"
done
[ $# -ge 1 ] || exit 0
D=$1
mkdir -p "$D/sumo/fine"
echo "$TABLE" | while read -r m r lo hi nt; do
  [ -n "$m" ] || continue
  nice -n 19 "$B" sweep "$S/sumo-alpha-star-fine-$m-$r.xml" --jobs 2 -o "$D/sumo/fine/fine-$m-$r.csv"
done
# join: one header, then every file's rows, in the table's order
for m in $(echo "$TABLE" | awk '{ print $1 }' | uniq); do
  first=1
  for r in $(echo "$TABLE" | awk -v m="$m" '$1 == m { print $2 }'); do
    if [ $first = 1 ]; then cat "$D/sumo/fine/fine-$m-$r.csv"; first=0; else tail -n +2 "$D/sumo/fine/fine-$m-$r.csv"; fi
  done >"$D/sumo/sumo-alpha-star-fine-$m.csv"
done
