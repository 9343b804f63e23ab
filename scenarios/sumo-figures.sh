#!/bin/sh
# Draws the SUMO figures of scenarios/COMPARISON.md (issue 7 point 3) from the result CSVs:
#   FIGDIR/alpha-star-vs-rho-sumo.svg   alpha*(rho) at f_B = 1, one lane, L = 500, the
#       authors' window 1000 + 3000: the CA (fig-alpha-star-authors.csv, 50 trials) and
#       SUMO Krauss and IDM (sumo/sumo-alpha-star-fine-M.csv, sumo-alpha-star-fine.sh; a density
#       with a rerun sumo/sumo-alpha-star-fineN-M-R.csv, N = 24 or 40 trials, from that file);
#       midpoint rule, solid: alpha*, dashed: its 95 % bootstrap interval
#   FIGDIR/multilane-sumo.svg          flow vs rho on two lanes, f_B = 0.5 (sumo-multilane.xml):
#       the CA on the same reduced grid (sumo/sumo-multilane-CA.csv), Krauss, IDM
#   FIGDIR/multilane-sumo-speed-bus.svg the buses' speed of the same runs
#
#   sh scenarios/sumo-figures.sh DIR [FIGDIR]     (FIGDIR default: scenarios/figures)
#
# DIR: a run directory (DIR/NAME.csv, DIR/sumo/NAME.csv) or the repo's scenarios/results/
# (ca/ and sumo/ with .csv.gz). A figure whose CSVs are missing is skipped (and said so).
# Environment: BUSCA (default ./build/src/cli/busca); EXT (default svg; png, pdf).
set -eu
[ $# -ge 1 ] || { echo "usage: sh scenarios/sumo-figures.sh DIR [FIGDIR]" >&2; exit 2; }
G=${2:-$(dirname "$0")/figures}
B=${BUSCA:-./build/src/cli/busca}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
if [ -f "$(dirname "$0")/results-stage.sh" ]; then
  . "$(dirname "$0")/results-stage.sh"
  D=$(stage_results "$1" "$T/in")
else D=$1; fi
mkdir -p "$G"
f() { [ -f "$D/$1" ] && echo "$D/$1" || true; }
skip() { echo "sumo-figures.sh: $1 missing, skipped" >&2; }

# alpha*(rho): one CSV of (family, bound, density_requested, alpha) rows
# SUMO: the fine pass, each density from the file with the most trials there (fine_merge,
# results-stage.sh)
ASA=$(f fig-alpha-star-authors.csv); FK=$(f sumo/sumo-alpha-star-fine-Krauss.csv); FI=$(f sumo/sumo-alpha-star-fine-IDM.csv)
if command -v fine_merge >/dev/null 2>&1; then
  fine_merge "$D" Krauss "$T/fine-Krauss.csv"; fine_merge "$D" IDM "$T/fine-IDM.csv"
  FK=$([ -f "$T/fine-Krauss.csv" ] && echo "$T/fine-Krauss.csv" || true); FI=$([ -f "$T/fine-IDM.csv" ] && echo "$T/fine-IDM.csv" || true)
fi
if [ -n "$ASA$FK$FI" ]; then
  trials=""
  echo "family,bound,density_requested,alpha" >"$T/as.csv"
  for p in "CA:$ASA" "SUMO Krauss:$FK" "SUMO IDM:$FI"; do
    fam=${p%%:*}; F=${p#*:}
    [ -n "$F" ] || { skip "the $fam rows"; continue; }
    "$B" analyze crossover "$F" -x alpha -y speed --by density_requested -o "$T/x.csv"
    awk -F, -v fam="$fam" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
      $h["status"] == "found" && $h["density_requested"] >= 0.15 && $h["density_requested"] <= 0.65 {
        printf "%s,α*,%s,%s\n%s,95 %% lower,%s,%s\n%s,95 %% upper,%s,%s\n", fam, $1, $h["x_star"], fam, $1, $h["x_star_lo"], fam, $1, $h["x_star_hi"] }' "$T/x.csv" >>"$T/as.csv"
    # the trials of the family, for the title: "Krauss 4, 40 at ρ = 0.4"
    tr=$(awk -F, -v fam="${fam#SUMO }" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
      $h["density_requested"] >= 0.15 && $h["density_requested"] <= 0.65 { t = $h["trials"]; if (!(t in c)) o[++n] = t; c[t]++; g[t] = (c[t] > 1 ? g[t] ", " : "") $1 }
      END { m = 1; for (i = 2; i <= n; i++) if (c[o[i]] > c[o[m]]) m = i
        printf "%s %s", fam, o[m]; for (i = 1; i <= n; i++) if (i != m) printf ", %s at ρ = %s", o[i], g[o[i]] }' "$T/x.csv")
    trials="${trials:+$trials; }$tr"
  done
  "$B" plot "$T/as.csv" -x density_requested -y alpha --by family --by bound --raw --logy \
    --dashed "bound=95 % lower" --dashed "bound=95 % upper" --name family= --name bound= --label "bound=α*=" \
    --ylabel "α* (midpoint rule)" --title "α*(ρ), f_B = 1, one lane, L = 500, 1000 + 3000 steps (trials: $trials)" \
    -o "$G/alpha-star-vs-rho-sumo.${EXT:-svg}"
else skip "fig-alpha-star-authors.csv and sumo/sumo-alpha-star-fine-*.csv"; fi

# two lanes
MC=$(f sumo/sumo-multilane-CA.csv); MK=$(f sumo/sumo-multilane-Krauss.csv); MI=$(f sumo/sumo-multilane-IDM.csv)
if [ -n "$MK$MI" ]; then
  # shellcheck disable=SC2086
  "$B" plot $MC $MK $MI -x density_requested -y flow --by car_following --by alpha --where bus_fraction=0.5 \
    --dashed car_following=nasch --label car_following=nasch=CA \
    --title "two lanes, f_B = 0.5, L = 250, 1000 + 3000 steps (CA 50 trials, SUMO 2)" -o "$G/multilane-sumo.${EXT:-svg}"
  # shellcheck disable=SC2086
  "$B" plot $MC $MK $MI -x density_requested -y speed_bus --by car_following --by alpha --where bus_fraction=0.5 \
    --dashed car_following=nasch --label car_following=nasch=CA \
    --title "two lanes, f_B = 0.5: the buses' speed (CA 50 trials, SUMO 2)" -o "$G/multilane-sumo-speed-bus.${EXT:-svg}"
else skip "sumo/sumo-multilane-*.csv"; fi
