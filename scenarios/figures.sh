#!/bin/sh
# Draws the full-scale figures of scenarios/REPRODUCTION.md from the CSVs of
# scenarios/run-figures.sh (DIR/NAME.csv: Table 1's window 3000 + 3000;
# DIR/NAME-authors.csv: the authors' 1000 + 3000), with busca plot and busca analyze.
#
#   sh scenarios/figures.sh DIR [FIGDIR]       (FIGDIR default: scenarios/figures)
#
# DIR may also be the repo's scenarios/results/ (ca/NAME.csv.gz; results-stage.sh).
# One figure per paper figure and window: FIGDIR/full-NAME.svg and
# FIGDIR/full-NAME-authors.svg. A figure whose CSV is missing is skipped (and said so).
# Environment: BUSCA (default ./build/src/cli/busca).
set -eu
[ $# -ge 1 ] || { echo "usage: sh scenarios/figures.sh DIR [FIGDIR]" >&2; exit 2; }
G=${2:-$(dirname "$0")/figures}
B=${BUSCA:-./build/src/cli/busca}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/results-stage.sh"
D=$(stage_results "$1" "$T/in")
mkdir -p "$G"
ntr() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "trials") c = i; next } { print $c; exit }' "$1"; }
skip() { echo "figures.sh: $1 missing, skipped" >&2; }
for w in "" -authors; do
  case $w in "") win="3000 + 3000" ;; *) win="1000 + 3000" ;; esac
  fd=$D/fig-fundamental-single$w.csv
  if [ -f "$fd" ]; then
    # f_B = 0 once (its three alpha values are copies of one curve)
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next }
      $h["bus_fraction"] != 0 || $h["alpha"] == 0.001' "$fd" >"$T/fd.csv"
    "$B" plot "$T/fd.csv" -x density_requested -y flow --by bus_fraction --by alpha --dashed bus_fraction=0 \
      --title "fig:fundamental, one lane, L = 500, $win steps ($(ntr "$fd") trials)" -o "$G/full-fundamental$w.svg"
  else skip "$fd"; fi
  mx=$D/fig-mixed-single$w.csv
  if [ -f "$mx" ]; then
    "$B" plot "$mx" -x density_requested -y flow --by bus_fraction \
      --title "fig:fundamental (mixed), α = 10^{-3}, L = 500, $win steps ($(ntr "$mx") trials)" -o "$G/full-mixed$w.svg"
  else skip "$mx"; fi
  sva=$D/fig-speed-vs-alpha$w.csv
  if [ -f "$sva" ]; then
    "$B" plot "$sva" -x alpha -y speed --by density_requested --logx \
      --title "fig:lambda_crossovers (a), f_{B} = 1, L = 500, $win steps ($(ntr "$sva") trials)" -o "$G/full-speed-vs-alpha$w.svg"
  else skip "$sva"; fi
  # the alpha* grids: from their rows, else from the committed crossover table
  # (NAME-crossover.csv: the same busca analyze crossover, written by it)
  crit=$D/fig-alpha-critical$w.csv
  [ -f "$crit" ] || crit=$D/fig-alpha-critical$w-crossover.csv
  [ -f "$crit" ] || [ -n "$w" ] || crit=$D/fig-alpha-critical-t10.csv   # the 10-trial run
  if [ -f "$crit" ]; then
    case $crit in
      *-crossover.csv) cp "$crit" "$T/s.csv" ;;
      *) "$B" analyze crossover "$crit" -x alpha -y speed --by bus_fraction --by density_requested -o "$T/s.csv" ;;
    esac
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/s.csv" >"$T/sf.csv"
    "$B" plot "$T/sf.csv" -x density_requested -y x_star --by bus_fraction --logy --raw \
      --ylabel "α* (midpoint of the speed drop)" \
      --title "fig:lambda_crossovers (b), L = 500, $win steps ($(ntr "$crit") trials)" -o "$G/full-alpha-critical$w.svg"
  else skip "$crit"; fi
  dw=$D/fig-dwell$w.csv
  if [ -f "$dw" ]; then
    "$B" plot "$dw" -x density_requested -y speed --by dwell \
      --title "fig:bus_waiting (a), f_{B} = 1, α = 10^{-2}, L = 500, $win steps ($(ntr "$dw") trials)" -o "$G/full-bus-waiting-a$w.svg"
  else skip "$dw"; fi
  dwc=$D/fig-dwell-critical$w.csv
  [ -f "$dwc" ] || dwc=$D/fig-dwell-critical$w-crossover.csv
  [ -f "$dwc" ] || [ -n "$w" ] || dwc=$D/fig-dwell-critical-t10.csv   # the 10-trial run
  if [ -f "$dwc" ]; then
    case $dwc in
      *-crossover.csv) cp "$dwc" "$T/d.csv" ;;
      *) "$B" analyze crossover "$dwc" -x alpha -y speed --by dwell --by density_requested -o "$T/d.csv" ;;
    esac
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/d.csv" >"$T/df.csv"
    "$B" plot "$T/df.csv" -x density_requested -y x_star --by dwell --logy --raw \
      --ylabel "α* (midpoint of the speed drop)" \
      --title "fig:bus_waiting (b), f_{B} = 1, L = 500, $win steps ($(ntr "$dwc") trials)" -o "$G/full-bus-waiting-b$w.svg"
  else skip "$dwc"; fi
  # fig-multilane.xml whole, or in two parts: f_B = 0.5 with its three alpha (-bus) and
  # f_B = 0 once (-nasch: alpha = 10^-3; without buses alpha does nothing); for the paper
  # window, the 10-trial runs (-t10) when the 50-trial ones are missing
  ml=$D/fig-multilane$w.csv; mlf=$ml
  for v in "$w" "$w-t10"; do
    [ "$v" != -authors-t10 ] || continue
    [ -f "$ml" ] || { ml=$D/fig-multilane$v.csv; mlf=$ml; }
    if [ ! -f "$ml" ] && [ -f "$D/fig-multilane-bus$v.csv" ] && [ -f "$D/fig-multilane-nasch$v.csv" ]; then
      ml=$D/fig-multilane-bus$v.csv; mlf="$ml $D/fig-multilane-nasch$v.csv"
    fi
  done
  if [ -f "$ml" ]; then
    # shellcheck disable=SC2086
    "$B" plot $mlf -x density_requested -y flow --by bus_fraction --by alpha --dashed bus_fraction=0 \
      --title "fig:fd_multi_alpha, two lanes, f_{B} = 0.5, L = 500, $win steps ($(ntr "$ml") trials)" -o "$G/full-multilane$w.svg"
  else skip "$ml"; fi
done
asa=$D/fig-alpha-star-authors.csv
if [ -f "$asa" ]; then
  "$B" plot "$asa" -x alpha -y speed --by density_requested --logx --no-errors \
    --title "fig:lambda_crossovers (a) on the authors' grid, f_{B} = 1, L = 500, 1000 + 3000 steps ($(ntr "$asa") trials)" \
    -o "$G/full-alpha-star-authors.svg"
  "$B" analyze crossover "$asa" -x alpha -y speed --by density_requested -o "$T/a.csv"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/a.csv" >"$T/af.csv"
  "$B" plot "$T/af.csv" -x density_requested -y x_star --logy --raw --ylabel "α* (midpoint of the speed drop)" \
    --title "fig:lambda_crossovers (b) on the authors' grid, f_{B} = 1, 1000 + 3000 steps ($(ntr "$asa") trials)" \
    -o "$G/full-alpha-star-vs-rho-authors.svg"
else skip "$asa"; fi
cap=$D/fig-capacity.csv
if [ -f "$cap" ]; then
  "$B" plot "$cap" -x capacity -y t_cap --by alpha --by density_requested \
    --title "fig:time_to_fill, f_{B} = 1, L = 500 ($(ntr "$cap") trials)" -o "$G/full-time-to-fill.svg"
else skip "$cap"; fi
# the periodic stops: Table 1's window (fig-waiting-time.csv, else the 23-density
# fig-waiting-time-reduced.csv), then the authors window (fig-waiting-time-authors.csv,
# with fig-periodic-baseline-authors.csv, else the Table 1 baseline)
for w in "" -authors; do
  wt=$D/fig-waiting-time$w.csv
  [ -f "$wt" ] || [ -n "$w" ] || wt=$D/fig-waiting-time-reduced.csv
  bl=$D/fig-periodic-baseline$w.csv
  [ -f "$bl" ] || bl=$D/fig-periodic-baseline.csv
  [ -f "$bl" ] || bl=$D/fig-periodic-baseline-reduced.csv
  case $w in "") win="" ;; *) win=", 1000 + 3000 steps" ;; esac
  if [ -f "$wt" ] && [ -f "$bl" ]; then
    nd=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "density_requested") c = i; next } !($c in s) { s[$c] = 1; n++ } END { print n }' "$wt")
    for fb in 1 0.03; do
      "$B" plot "$wt" "$bl" -x density_requested -y speed --where bus_fraction=$fb --where bus_fraction=0 \
        --by bus_fraction --by stop_spacing --dashed bus_fraction=0 --label bus_fraction=0="NaSch (no buses)" \
        --label bus_fraction=$fb= \
        --title "fig:fd_stations, f_{B} = $fb, L = 5120, A = 2$win ($(ntr "$wt") trials, $nd densities)" -o "$G/full-fd-stations-fB$fb$w.svg" ||
        echo "figures.sh: no rows for f_B = $fb in $wt, skipped" >&2
    done
    for fb in 1 0.5 0.25 0.03; do
      "$B" plot "$wt" -x density_requested -y wait_mean_min --where bus_fraction=$fb --by stop_spacing --logy \
        --title "fig:waiting_time, f_{B} = $fb, L = 5120, A = 2$win ($(ntr "$wt") trials, $nd densities)" -o "$G/full-waiting-time-fB$fb$w.svg" ||
        echo "figures.sh: no rows for f_B = $fb in $wt, skipped" >&2
    done
  else skip "$wt or $bl"; fi
done
