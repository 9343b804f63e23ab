#!/bin/sh
# Why SUMO's bus platoons move at 0.21 cells/step against the CA's 0.50
# (scenarios/COMPARISON.md, "Why the SUMO platoon is slower: measured").
#
#   sh scenarios/sumo-platoon.sh OUTDIR
#
# 1. A lone bus (L = 500, one vehicle: density 0.002) at alpha = 1: every empty cell
#    refills at once, so the bus stops at every cell it can; the stop-go cycle alone,
#    no car following. Krauss and IDM, SUMO steps 1.65 ... 0.165 s, sigma 0 and 0.5
#    (Krauss 1.65 s: sigma 0 ... 1), T_wait = 1, 2, 4. 200 + 2000 steps, 3 trials.
# 2. The platoon of COMPARISON.md (rho = 0.05, alpha = 0.01, f_B = 1, L = 500,
#    1000 + 2000 steps, 3 trials) under the same variations, and the CA beside it.
# Writes OUTDIR/lone-*.csv, OUTDIR/platoon-*.csv and prints one summary line per run:
# speed_bus (mean +- s.e. over trials), boardings in the window, steps per boarding,
# cells driven per boarding, and the time lost per stop in CA steps
# (= steps per boarding - T_wait - cells per boarding / vmax).
# Environment: BUSCA (default ./build/src/cli/busca), NICE (default 10).
set -eu
[ $# -eq 1 ] || { echo "usage: sh scenarios/sumo-platoon.sh OUTDIR" >&2; exit 2; }
out=$1
B=${BUSCA:-./build/src/cli/busca}
N=${NICE:-10}
mkdir -p "$out"
summary() { # $1 label, $2 CSV, $3 T_wait, $4 measured steps
  awk -F, -v label="$1" -v dw="$3" -v T="$4" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { s += $c["speed_bus"]; ss += $c["speed_bus"] ^ 2; b += $c["boarded"]; n++ }
    END { m = s / n; v = n > 1 ? (ss - n * m * m) / (n - 1) / n : 0; se = v > 0 ? sqrt(v) : 0; b /= n
          spb = T / b; cpb = m * T / b
          printf "%-34s speed_bus %.4f +- %.4f  boarded %6.0f  steps/boarding %5.2f  cells/boarding %4.2f  lost/stop %5.2f\n",
                 label, m, se, b, spb, cpb, spb - dw - cpb / 5 }' "$2"
}
lone="--density 0.002 --alpha 1 --transient 200 --steps 2000 --trials 3"
for dw in 1 2 4; do
  nice -n "$N" "$B" run $lone --dwell "$dw" >"$out/lone-ca-$dw.csv"
  summary "lone CA p_slow=0.1 T_wait=$dw" "$out/lone-ca-$dw.csv" "$dw" 2000
  nice -n "$N" "$B" run $lone --dwell "$dw" --p-slow 0 >"$out/lone-ca0-$dw.csv"
  summary "lone CA p_slow=0 T_wait=$dw" "$out/lone-ca0-$dw.csv" "$dw" 2000
done
for cf in Krauss IDM; do for sl in 1.65 0.825 0.55 0.165; do for sg in 0 0.5; do for dw in 1 2 4; do
  [ "$cf" = IDM ] && [ "$sg" != 0 ] && continue     # sigma does nothing in SUMO's IDM
  f=$out/lone-$cf-$sl-$sg-$dw.csv
  nice -n "$N" "$B" sumo $lone --car-following "$cf" --step-length "$sl" --sigma "$sg" --dwell "$dw" -o "$f"
  summary "lone $cf dt=$sl sigma=$sg T_wait=$dw" "$f" "$dw" 2000
done; done; done; done
for sg in 0.1 0.2 0.3 0.7 1; do
  f=$out/lone-Krauss-1.65-$sg-1.csv
  nice -n "$N" "$B" sumo $lone --sigma "$sg" -o "$f"
  summary "lone Krauss dt=1.65 sigma=$sg T_wait=1" "$f" 1 2000
done
platoon="--density 0.05 --alpha 0.01 --transient 1000 --steps 2000 --trials 3"
for ps in 0 0.1; do
  nice -n "$N" "$B" run $platoon --p-slow "$ps" >"$out/platoon-ca-$ps.csv"
  summary "platoon CA p_slow=$ps" "$out/platoon-ca-$ps.csv" 1 2000
done
for cfg in "Krauss 1.65 0.5" "Krauss 1.65 0.3" "Krauss 1.65 0.2" "Krauss 1.65 0.1" "Krauss 1.65 0" \
           "Krauss 0.55 0.5" "Krauss 0.55 0" "Krauss 0.165 0.5" "Krauss 0.165 0" \
           "IDM 1.65 0" "IDM 0.55 0" "IDM 0.165 0"; do
  set -- $cfg
  f=$out/platoon-$1-$2-$3.csv
  nice -n "$N" "$B" sumo $platoon --car-following "$1" --step-length "$2" --sigma "$3" -o "$f"
  summary "platoon $1 dt=$2 sigma=$3" "$f" 1 2000
done
