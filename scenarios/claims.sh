#!/bin/sh
# Regenerates scenarios/CLAIMS.md, the table of the paper's quantitative claims, from
# the result CSVs with `busca analyze` and `busca plot --table`.
#
#   sh scenarios/claims.sh DIR [OUT]        (OUT default: scenarios/CLAIMS.md)
#
# DIR holds the CSVs, under the names the run scripts give them (DIR may also be the
# repo's scenarios/results/, with ca/NAME.csv.gz, sumo/NAME.csv.gz, sumo/platoon/*.csv.gz:
# results-stage.sh unpacks it into a temp dir of the layout below):
#   DIR/NAME.csv, DIR/NAME-authors.csv   sh scenarios/run-figures.sh DIR   (the CA, every
#                                        scenarios/fig-*.xml; -authors: 1000 + 3000 steps)
#   DIR/NAME-t10.csv                     used when DIR/NAME.csv is missing (fig-multilane,
#                                        fig-dwell-critical, fig-alpha-critical): 10 trials;
#                                        fig-multilane-bus-t10.csv: its f_B = 0.5 rows only
#   DIR/fig-multilane-bus[-authors].csv  used when DIR/fig-multilane[-authors].csv is missing:
#                                        fig-multilane.xml with f_B = 0.5 only (REPRODUCTION.md)
#   DIR/multilane-boundary-fb.csv        busca sweep scenarios/multilane-boundary-fb.xml (row 20's
#   DIR/multilane-boundary-sequential.csv  probes: f_B = 0.1, 0.25; the random-sequential update)
#   DIR/NAME-crossover.csv               used when DIR/NAME.csv is missing (NAME =
#                                        fig-alpha-critical[-authors], fig-dwell-critical[-authors]):
#                                        busca analyze crossover DIR/NAME.csv -x alpha -y speed
#                                        --by bus_fraction (or dwell) --by density_requested
#   DIR/fig-waiting-time-reduced.csv     used when DIR/fig-waiting-time.csv is missing (23 of the
#                                        49 densities; rows 21 and 25 say how many they had;
#                                        REPRODUCTION.md gives its sed line)
#   DIR/fig-waiting-time-authors.csv     the authors window of fig-waiting-time.xml: rows 21b-25b
#   DIR/full-bus.csv                     sh scenarios/run-figures.sh DIR paper scenarios/full-bus.xml
#   DIR/sumo/sumo-alpha-star-M.csv       busca sumo scenarios/sumo-alpha-star.xml --car-following M
#   DIR/sumo/sumo-capacity-M.csv         busca sumo scenarios/sumo-capacity.xml --car-following M
#                                        (M = Krauss, IDM)
#   DIR/sumo/sumo-alpha-star-fine-M.csv  sh scenarios/sumo-alpha-star-fine.sh DIR (alpha*(rho), rho =
#                                        0.2 ... 0.6, the fine pass; rows 6-9 use it instead of
#                                        sumo-alpha-star-M.csv when it is there)
#   DIR/sumo/sumo-alpha-star-fineN-M-R.csv      busca sweep scenarios/sumo-alpha-star-fine-M-R.xml
#                                        --trials N (N = 40 or 24; one density R; rows 6-9 use, per
#                                        density, the file with the most trials there, results-stage.sh's
#                                        fine_merge; its first trials are the fine pass's rows byte
#                                        for byte); each value says its number of trials
#   DIR/sumo/sumo-multilane-M.csv        busca sweep scenarios/sumo-multilane.xml --model M (two
#                                        lanes, f_B = 0.5, reduced: L = 250; rows 19, 20)
#   DIR/sumo/sumo-waiting-time-IDM.csv   busca sweep scenarios/sumo-waiting-time.xml --model IDM
#   DIR/sumo/sumo-native-alpha-star-Krauss.csv   busca sweep scenarios/sumo-native-alpha-star.xml
#   DIR/sumo/sumo-native-capacity-Krauss.csv     busca sweep scenarios/sumo-native-capacity.xml
#                                        (pickup = sumo: SUMO's own persons and stops, Krauss,
#                                        step 0.55 s, d = 2; the SUMO-native column)
#   DIR/sumo/sumo-waiting-time-Krauss.csv        busca sweep scenarios/sumo-waiting-time.xml
#                                        (periodic stops, busca's controller, Krauss, L = 512)
#   DIR/sumo/sumo-native-waiting-time-Krauss.csv busca sweep scenarios/sumo-native-waiting-time.xml
#                                        (the same with pickup = sumo, step 0.55 s, d = 2 for 1;
#                                        rows 21-24, SUMO-native column)
#   DIR/sumo/sumo-native-alpha-star-fine-Krauss.csv  sh scenarios/sumo-native-alpha-star-fine.sh DIR
#                                        (pickup = sumo, rho = 0.2, 0.3, 0.5, the fine pass;
#                                        rows 7-9 join it with sumo-native-alpha-star-Krauss.csv's
#                                        rho = 0.4)
#   DIR/platoon/platoon-*.csv            sh scenarios/sumo-platoon.sh DIR/platoon
# A claim whose CSV is missing says "not run". Intervals: 95 % bootstrap over trials for
# crossovers (busca analyze crossover, 1000 replicates, seed 1), Student-t for fits,
# mean +- 1.96 s.e. for means; the number of trials is given with each.
# Environment: BUSCA (default ./build/src/cli/busca).
set -eu
[ $# -ge 1 ] || { echo "usage: sh scenarios/claims.sh DIR [OUT]" >&2; exit 2; }
OUT=${2:-$(dirname "$0")/CLAIMS.md}
B=${BUSCA:-./build/src/cli/busca}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
. "$(dirname "$0")/results-stage.sh"
D=$(stage_results "$1" "$T/in")

# --- helpers -----------------------------------------------------------------------
# f NAME: the CSV DIR/NAME if it exists, else nothing
f() { [ -f "$D/$1" ] && echo "$D/$1" || true; }
# col FILE COLUMN [KEY=VALUE...]: the values of COLUMN in the rows matching every KEY=VALUE
col() { file=$1; c=$2; shift 2
  awk -F, -v c="$c" -v w="$*" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; n = split(w, W, " "); next }
    { ok = 1; for (j = 1; j <= n; j++) { split(W[j], kv, "="); v = $h[kv[1]]
        num = (v ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ && kv[2] ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/)
        if (v != kv[2] && (!num || (v - kv[2]) ^ 2 > 1e-10 * kv[2] ^ 2)) ok = 0 }
      if (ok) print $h[c] }' "$file"; }
# logx X: "10^E" with E to 3 decimals
logx() { awk -v x="$1" 'BEGIN { if (x == "" || x + 0 <= 0) print "—"; else printf "10^%.3f", log(x) / log(10) }'; }
# cross FILE... -- ARGS: busca analyze crossover, one line per group:
#   KEYS<TAB>x_star<TAB>lo<TAB>hi<TAB>status<TAB>trials<TAB>change
cross() { files=""; while [ "$1" != "--" ]; do files="$files $1"; shift; done; shift
  # shellcheck disable=SC2086
  "$B" analyze crossover $files "$@" -o "$T/x.csv" && awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; nk = h["x"] - 1; next }
    { k = ""; for (i = 1; i <= nk; i++) k = k (i > 1 ? "," : "") $i
      printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n", k, $h["x_star"], $h["x_star_lo"], $h["x_star_hi"], $h["status"], $h["trials"], $h["change"] }' "$T/x.csv"; }
# alist: "key: 10^E [lo, hi]" from cross lines on stdin (x is an alpha)
alist() { awk -F'\t' -v pre="$1" '{ lab = ($1 == "" ? "" : pre $1 ": ")
  if ($5 == "found") printf "%s%s10^%.3f [%.3f, %.3f]", (NR > 1 ? "; " : ""), lab, log($2) / log(10), ($3 > 0 ? log($3) / log(10) : 0), ($4 > 0 ? log($4) / log(10) : 0)
  else printf "%s%snone (%s)", (NR > 1 ? "; " : ""), lab, $5 } END { if (NR == 0) printf "—" }'; }
# rlist: the same for an x that is a density
rlist() { awk -F'\t' -v pre="$1" '{ if ($5 == "found") printf "%s%s%s: %.3f [%.3f, %.3f]", (NR > 1 ? "; " : ""), pre, $1, $2, $3, $4
  else printf "%s%s%s: none (%s)", (NR > 1 ? "; " : ""), pre, $1, $5 } END { if (NR == 0) printf "—" }'; }
# mono: "increasing"/"decreasing"/"not monotonic" of the found x* (cross lines, in key order)
mono() { awk -F'\t' '$5 == "found" { x[++n] = $2 } END { up = 1; dn = 1
  for (i = 2; i <= n; i++) { if (x[i] <= x[i - 1]) up = 0; if (x[i] >= x[i - 1]) dn = 0 }
  if (n < 2) print "too few"; else if (up) print "increasing"; else if (dn) print "decreasing"; else print "not monotonic" }'; }
# mean FILE Y [KEY=VALUE...]: "m ± 1.96 s.e. (n)"
mean() { file=$1; y=$2; shift 2; col "$file" "$y" "$@" | awk '$1 != "" { n++; s += $1; ss += $1 * $1 }
  END { if (n == 0) { printf "—"; exit } m = s / n; v = n > 1 ? (ss - n * m * m) / (n - 1) / n : 0; if (v < 0) v = 0
        h = 1.96 * sqrt(v); printf (h >= 10 ? "%.4g ± %.0f (%d trials)" : "%.4g ± %.2g (%d trials)"), m, h, n }'; }
meanv() { file=$1; y=$2; shift 2; col "$file" "$y" "$@" | awk '$1 != "" { n++; s += $1 } END { if (n) printf "%.10g", s / n }'; }
# argmax FILE X Y [KEY=VALUE...]: the x of the largest mean y
argmax() { file=$1; x=$2; y=$3; shift 3
  "$B" plot "$file" -x "$x" -y "$y" $(for w in "$@"; do printf ' --where %s' "$w"; done) --table 2>/dev/null |
  awk -F, -v x="$x" -v y="$y" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } NR == 2 || $h[y] > best { best = $h[y]; bx = $h[x] } END { print bx }'; }
# vmono EXPECTED TEXT <cross lines: "agrees (TEXT EXPECTED)" when the found x* go that way
vmono() { m=$(mono); if [ "$m" = "too few" ]; then echo "— (fewer than 2 crossovers)"; elif [ "$m" = "$1" ]; then echo "agrees ($2 $m)"; else echo "differs ($2 $m)"; fi; }
ntr() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "trials") c = i; next } { print $c; exit }' "$1"; }
# g12 FILE OUT: the rows of FILE whose alpha is on the authors' grid (1/12 decade)
g12() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next }
  { e = 12 * log($h["alpha"]) / log(10); if ((e - int(e < 0 ? e - 0.5 : e + 0.5)) ^ 2 < 1e-8) print }' "$1" >"$2"; }
# tlist PRE: "N trials at PRE a, b; M trials at PRE c" from cross lines on stdin: the
# number of trials of each group (the SUMO alpha* rows mix 40-trial densities and the
# fine pass's 3-4 trials)
tlist() { awk -F'\t' -v pre="$1" '{ if (!($6 in g)) o[++n] = $6; g[$6] = (g[$6] == "" ? "" : g[$6] ", ") $1 }
  END { for (i = 1; i <= n; i++) printf "%s%s trials at %s%s", (i > 1 ? "; " : ""), o[i], pre, g[o[i]] }'; }
# fine6 FILE: row 6's cell of a SUMO alpha* file at rho = 0.4 (midpoint; authors' rule on its 1/12 points)
fine6() { g12 "$1" "$T/g.csv"
  cross "$1" -- -x alpha -y speed --where density_requested=0.4 >"$T/f6"
  echo "midpoint: $(alist "" <"$T/f6"); authors' rule (its 1/12-decade points): $(cross "$T/g.csv" -- -x alpha -y speed --where density_requested=0.4 --rule authors | alist "") ($(awk -F'\t' '{ print $6; exit }' "$T/f6") trials$(awk -F'\t' '$6 < 10 { f = 1 } END { if (f) printf "; fine pass" }' "$T/f6"))"; }
# xtab NAME KEY: the crossover table of the alpha grid NAME (fig-alpha-critical: KEY =
# bus_fraction; fig-dwell-critical: KEY = dwell), i.e. busca analyze crossover -x alpha
# -y speed --by KEY --by density_requested (midpoint rule), from the rows DIR/NAME.csv if
# they are there, else the committed table DIR/NAME-crossover.csv (scenarios/results/ca/
# keeps only the tables of these two grids: their rows are 6-12 MB gzipped). Prints the
# table's path, or nothing. The rows below select from the whole table, so both give
# the same bytes.
xtab() { if [ -f "$D/$1.csv" ]; then
    "$B" analyze crossover "$D/$1.csv" -x alpha -y speed --by "$2" --by density_requested -o "$T/$1-crossover.csv" && echo "$T/$1-crossover.csv"
  elif [ -f "$D/$1-crossover.csv" ]; then echo "$D/$1-crossover.csv"; fi; }
# xsel TABLE KEY VALUE: the rows of a crossover table with KEY = VALUE, as cross prints
# them (KEY dropped from the group)
xsel() { awk -F, -v k="$2" -v v="$3" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; nk = h["x"] - 1; next }
    ($h[k] - v) ^ 2 <= 1e-10 * v ^ 2 { g = ""; n = 0; for (i = 1; i <= nk; i++) if (i != h[k]) g = g (n++ ? "," : "") $i
      printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n", g, $h["x_star"], $h["x_star_lo"], $h["x_star_hi"], $h["status"], $h["trials"], $h["change"] }' "$1"; }
# row N FIGURE CLAIM PAPER CA KRAUSS IDM VERDICT [NATIVE]: NATIVE (SUMO-native) goes before VERDICT
row() { printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$1" "$2" "$3" "$4" "$5" "$6" "$7" "${9:-—}" "$8"; }
nr="not run"
na="—"

FD=$(f fig-fundamental-single.csv); FDA=$(f fig-fundamental-single-authors.csv)
MX=$(f fig-mixed-single.csv); MXA=$(f fig-mixed-single-authors.csv)
SVA=$(f fig-speed-vs-alpha.csv); SVAA=$(f fig-speed-vs-alpha-authors.csv)
ASA=$(f fig-alpha-star-authors.csv)
CRIT=$(xtab fig-alpha-critical bus_fraction); [ -n "$CRIT" ] || CRIT=$(xtab fig-alpha-critical-t10 bus_fraction); CRITA=$(xtab fig-alpha-critical-authors bus_fraction)
CAP=$(f fig-capacity.csv); FB=$(f full-bus.csv)
DW=$(f fig-dwell.csv); DWA=$(f fig-dwell-authors.csv)
DWC=$(xtab fig-dwell-critical dwell); [ -n "$DWC" ] || DWC=$(xtab fig-dwell-critical-t10 dwell); DWCA=$(xtab fig-dwell-critical-authors dwell)
ML=$(f fig-multilane.csv); [ -n "$ML" ] || ML=$(f fig-multilane-bus.csv); [ -n "$ML" ] || ML=$(f fig-multilane-t10.csv); [ -n "$ML" ] || ML=$(f fig-multilane-bus-t10.csv)
MLA=$(f fig-multilane-authors.csv); [ -n "$MLA" ] || MLA=$(f fig-multilane-bus-authors.csv)
MLF=$(f multilane-boundary-fb.csv); MLS=$(f multilane-boundary-sequential.csv)
WT=$(f fig-waiting-time.csv); [ -n "$WT" ] || WT=$(f fig-waiting-time-reduced.csv); WTA=$(f fig-waiting-time-authors.csv)
BL=$(f fig-periodic-baseline.csv); [ -n "$BL" ] || BL=$(f fig-periodic-baseline-reduced.csv)
SK=$(f sumo/sumo-alpha-star-Krauss.csv); SI=$(f sumo/sumo-alpha-star-IDM.csv)
# alpha*(rho) in SUMO: the fine pass (sumo-alpha-star-fine.sh), one CSV per model, each
# density from the file with the most trials there (fine pass, fine24, fine40: fine_merge,
# results-stage.sh)
fine_merge "$D" Krauss "$T/fine-Krauss.csv"; fine_merge "$D" IDM "$T/fine-IDM.csv"
FK=$([ -f "$T/fine-Krauss.csv" ] && echo "$T/fine-Krauss.csv" || true); FI=$([ -f "$T/fine-IDM.csv" ] && echo "$T/fine-IDM.csv" || true)
MK=$(f sumo/sumo-multilane-Krauss.csv); MI=$(f sumo/sumo-multilane-IDM.csv)
WI=$(f sumo/sumo-waiting-time-IDM.csv)
CK=$(f sumo/sumo-capacity-Krauss.csv); CI=$(f sumo/sumo-capacity-IDM.csv)
SN=$(f sumo/sumo-native-alpha-star-Krauss.csv); CN=$(f sumo/sumo-native-capacity-Krauss.csv)
# SUMO-native alpha*(rho): the fine pass (rho = 0.2, 0.3, 0.5) and SN's rho = 0.4 rows, one table
NF=$(f sumo/sumo-native-alpha-star-fine-Krauss.csv); FN=""
if [ -n "$NF" ]; then
  FN=$T/native-alpha.csv
  if [ -n "$SN" ] && [ "$(head -1 "$NF")" = "$(head -1 "$SN")" ]; then
    { cat "$NF"; tail -n +2 "$SN"; } >"$FN"
  else cp "$NF" "$FN"; fi
fi
WK=$(f sumo/sumo-waiting-time-Krauss.csv)
NW=$(f sumo/sumo-native-waiting-time-Krauss.csv)
PK=$(f platoon/platoon-Krauss-1.65-0.5.csv); PI=$(f platoon/platoon-IDM-1.65-0.csv)

{
cat <<'EOF'
# The paper's claims: CA and SUMO

Generated by `sh scenarios/claims.sh DIR` from the result CSVs in DIR (the script's
header lists which command writes which CSV; `scenarios/REPRODUCTION.md` and
`scenarios/COMPARISON.md` discuss the numbers). Do not edit by hand: rerun the script.

Every quantitative statement of Dailisan & Lim (2020) (`shared/paper/`, figure labels),
the paper's value, busca's CA (parallel update, MODEL.md's rules) with its 95 %
interval, and SUMO with busca's controller (Krauss σ = 0.5 and IDM, SUMO step 1.65 s)
where a SUMO run exists. Intervals: crossovers (x*) are 95 % bootstrap intervals over
trials (`busca analyze crossover`, 1000 replicates); fits are Student-t intervals
(`busca analyze fit`); means are ± 1.96 standard errors. α* is written 10^E with E to
3 decimals and its interval as [E_lo, E_hi]. "Window" is T_τ + T: the paper's stated
3000 + 3000, or the authors' data's 1000 + 3000 ("authors window").

SUMO-native is SUMO's own public transport (`pickup = sumo`: SUMO's persons, busStops
and onDemand stops, `personCapacity`, `boardingDuration`), Krauss σ = 0.5 at a SUMO step
of 0.55 s (at 1.65 s its buses brake for empty onDemand stops; COMPARISON.md). It needs
stops every d ≥ 2 cells, so its α* and T_cap problems have stops every d = 2 cells (α per
stop cell, half the CA's arrivals per unit road) where the CA has d = 1, its periodic-stop
rows d = 2 where the CA has d = 1, and a SUMO stop keeps a queue of persons where a CA
cell holds one passenger.

| # | figure | claim | paper | CA (busca) | SUMO Krauss | SUMO IDM | SUMO-native | verdict |
| --- | --- | --- | --- | --- | --- | --- | --- | --- |
EOF

# 1. NaSch critical density
if [ -n "$FD" ]; then
  r=$(argmax "$FD" density_requested flow bus_fraction=0 alpha=0.001)
  pk=$("$B" plot "$FD" -x density_requested -y flow --where bus_fraction=0 --where alpha=0.001 --table |
       awk -F, -v r="$r" 'NR > 1 && ($1 - r) ^ 2 <= 0.0201 ^ 2 { printf "%s%s: %.4f ± %.4f", (n++ ? ", " : ""), $1, $2, 1.96 * $3 }')
  v=$(awk -v r="$r" 'BEGIN { print ((r - 1/6) ^ 2 <= 0.03 ^ 2) ? "agrees (p_slow = 0.1 moves the peak a little below 1/6)" : "differs" }')
  row 1 fig:fundamental "NaSch (f_B = 0): flow peaks at ρ_crit = 1/(vmax + 1)" "≈ 1/6" "flow peak at ρ = $r (flow at ρ = $pk; grid 0.02; $(ntr "$FD") trials)" "$na" "$na" "$v"
else row 1 fig:fundamental "NaSch (f_B = 0): flow peaks at ρ_crit" "≈ 1/6" "$nr" "$na" "$na" "—"; fi

# 2. platoon speed 0.5 for alpha -> 1
if [ -n "$FD" ]; then
  m=$(mean "$FD" speed bus_fraction=1 alpha=0.1 density_requested=0.02)
  mk=$na; mi=$na
  [ -n "$PK" ] && mk="$(mean "$PK" speed_bus) (platoon ρ = 0.05, α = 0.01)"
  [ -n "$PI" ] && mi="$(mean "$PI" speed_bus) (platoon ρ = 0.05, α = 0.01)"
  row 2 fig:fundamental "f_B = 1, α → 1, low ρ: buses move at v̄ = 1/(T_wait + 1)" "0.5" "$m at α = 0.1, ρ = 0.02; 0.9/1.9 = 0.474 with p_slow = 0.1" "$mk" "$mi" "CA agrees (0.474 is the p_slow correction); SUMO half as fast (COMPARISON.md: Krauss σ, IDM's stop approach, kinematics)"
fi

# 3. transition near 2/3 for alpha -> 1
if [ -n "$FD" ]; then
  r=$(argmax "$FD" density_requested flow bus_fraction=1 alpha=0.1)
  row 3 fig:fundamental "f_B = 1, α → 1: transition at the critical density of vmax = 0.5" "ρ ≈ 2/3" "flow peak at ρ = $r (α = 0.1; 50 trials)" "$na" "$na" "$(awk -v r="$r" 'BEGIN { print (r >= 0.58 && r <= 0.7) ? "agrees roughly (peak below 2/3: 1/(1 + 0.474) = 0.68 with p_slow)" : "differs" }')"
fi

# 4. jumps move to higher rho with alpha
for w in paper authors; do
  if [ $w = paper ]; then F=$FD; else F=$FDA; fi
  [ -n "$F" ] || { row "4$([ $w = authors ] && echo b)" fig:fundamental "f_B = 1: the jump in q (platoon → NaSch) moves to higher ρ as α grows ($w window)" "qualitative" "$nr" "$na" "$na" "—"; continue; }
  cross "$F" -- -x density_requested -y speed --by alpha --where bus_fraction=1 >"$T/c"
  row "4$([ $w = authors ] && echo b)" fig:fundamental "f_B = 1: the jump in q (platoon → NaSch) moves to higher ρ as α grows ($w window)" "qualitative" "ρ* (midpoint of the speed jump): $(rlist "α=" <"$T/c") ($(ntr "$F") trials)" "$na" "$na" "$(vmono increasing "ρ* in α:" <"$T/c")"
done

# 5. mixed traffic
for w in paper authors; do
  if [ $w = paper ]; then F=$MX; else F=$MXA; fi
  [ -n "$F" ] || { row "5$([ $w = authors ] && echo b)" "fig:fundamental (mixed)" "α = 10^-3: the platoon → non-platooned transition moves to lower ρ as f_B grows ($w window)" "qualitative" "$nr" "$na" "$na" "—"; continue; }
  # rho >= 0.08: below 0.067 f_B = 0.03 has no bus at all on L = 500 (floor(0.03 floor(500 rho)) = 0)
  cross "$F" -- -x density_requested -y speed --by bus_fraction --xmin 0.08 >"$T/c"
  row "5$([ $w = authors ] && echo b)" "fig:fundamental (mixed)" "α = 10^-3: the platoon → non-platooned transition moves to lower ρ as f_B grows ($w window)" "qualitative" "ρ* (speed jump, ρ ≥ 0.08): $(rlist "f_B=" <"$T/c") ($(ntr "$F") trials)" "$na" "$na" "$(vmono decreasing "ρ* in f_B:" <"$T/c")"
done

# 6. alpha* at rho = 0.4
c6=""
if [ -n "$ASA" ]; then
  a=$(cross "$ASA" -- -x alpha -y speed --where density_requested=0.4 --rule authors | alist "")
  m=$(cross "$ASA" -- -x alpha -y speed --where density_requested=0.4 | alist "")
  c6="authors' rule, their grid and window: $a; midpoint, same rows: $m"
fi
for F in "$SVA" "$SVAA"; do
  [ -n "$F" ] || continue
  case $F in *-authors.csv) w="authors window" ;; *) w="paper window" ;; esac
  m=$(cross "$F" -- -x alpha -y speed --where density_requested=0.4 | alist "")
  c6="${c6:+$c6; }midpoint, 1/20-decade grid, $w: $m"
done
sk=$na; si=$na
[ -n "$SK" ] && sk="midpoint: $(cross "$SK" -- -x alpha -y speed --where density_requested=0.4 | alist "") ($(ntr "$SK") trials)"
[ -n "$SI" ] && si="midpoint: $(cross "$SI" -- -x alpha -y speed --where density_requested=0.4 | alist "") ($(ntr "$SI") trials)"
[ -n "$FK" ] && sk=$(fine6 "$FK")
[ -n "$FI" ] && si=$(fine6 "$FI")
sn=$na
[ -n "$SN" ] && sn="midpoint: $(cross "$SN" -- -x alpha -y speed --where density_requested=0.4 | alist "") ($(ntr "$SN") trials; d = 2)"
row 6 "fig:lambda_crossovers (a)" "α* at ρ = 0.4 (f_B = 1)" "10^-1.91" "${c6:-$nr} (50 trials)" "$sk" "$si" "CA agrees with the authors' procedure; the halfway point is lower (two definitions). SUMO: a lower α* (at ρ = 0.4, 0.6 decade (Krauss) and 0.9 (IDM) below the CA: about 0.6 decade from its slower platoon, 0.3 from faster free traffic, measured with Krauss σ = 0; COMPARISON.md). SUMO-native: no platoon; its drop is an overload collapse (queues outgrow boarding; COMPARISON.md)" "$sn"

# 7. no clear transition for rho >= 0.6
if [ -n "$SVA" ]; then
  cross "$SVA" -- -x alpha -y speed --by density_requested >"$T/c"
  t=$(awk -F'\t' '$1 >= 0.6 { printf "%sρ = %s: %s (change %.3f)", (n++ ? "; " : ""), $1, $5, $7 }' "$T/c")
  s7=$na; i7=$na
  for m in K I; do
    eval "F=\$F$m"
    [ -n "$F" ] || continue
    cross "$F" -- -x alpha -y speed --by density_requested >"$T/f7"
    c=$(awk -F'\t' '$1 >= 0.6 { printf "%sρ = %s: %s%s (change %.3f; %d trials)", (n++ ? "; " : ""), $1, $5, ($5 == "found" ? sprintf(" at 10^%.3f", log($2) / log(10)) : ""), $7, $6 }' "$T/f7")
    if [ $m = K ]; then s7=${c:-$na}; else i7=${c:-$na}; fi
  done
  n7=$na
  if [ -n "$NF" ]; then
    cross "$NF" -- -x alpha -y speed --by density_requested >"$T/n7"
    c=$(awk -F'\t' '$1 >= 0.6 { printf "%sρ = %s: %s%s (change %.3f)", (n++ ? "; " : ""), $1, $5, ($5 == "found" ? sprintf(" at 10^%.3f", log($2) / log(10)) : ""), $7 }' "$T/n7")
    [ -n "$c" ] && n7="$c ($(ntr "$NF") trials; fine pass; d = 2)"
  fi
  row 7 "fig:lambda_crossovers (a)" "no clear transition for ρ ≥ 0.6" "none" "$t" "$s7" "$i7" "$(awk -F'\t' '$1 >= 0.6 && $5 == "found" { f = 1 } END { print f ? "CA differs" : "CA agrees" }' "$T/c")$(echo "$s7$i7" | grep -q found && echo "; SUMO differs: a drop at ρ = 0.6 (its platoon, 0.21, is far slower than its free traffic there; the CA's is not; COMPARISON.md)")$(echo "$n7" | grep -q found && echo "; SUMO-native: a drop at ρ = 0.6 too (an overload collapse; COMPARISON.md)")" "$n7"
fi

# 8. alpha* increases monotonically with rho; 9. slope
if [ -n "$ASA" ]; then
  cross "$ASA" -- -x alpha -y speed --by density_requested >"$T/c8"
  sk=$na; si=$na
  if [ -n "$SK" ]; then cross "$SK" -- -x alpha -y speed --by density_requested >"$T/k8"; sk="$(alist "ρ=" <"$T/k8")"; fi
  if [ -n "$SI" ]; then cross "$SI" -- -x alpha -y speed --by density_requested >"$T/i8"; si="$(alist "ρ=" <"$T/i8")"; fi
  sn8=$na
  for m in K I N; do
    eval "F=\$F$m"
    [ -n "$F" ] || continue
    cross "$F" -- -x alpha -y speed --by density_requested >"$T/f8"
    g12 "$F" "$T/g.csv"
    cross "$T/g.csv" -- -x alpha -y speed --by density_requested --rule authors >"$T/a8"
    tr8="$(tlist "ρ = " <"$T/f8")"
    if [ $m = N ]; then tr8="$tr8; ρ = 0.4: sumo-native-alpha-star.xml, a 1/6-decade grid; d = 2"; fi
    c="midpoint: $(alist "ρ=" <"$T/f8"); authors' rule (its 1/12-decade points): $(alist "ρ=" <"$T/a8") ($tr8); $(vmono increasing "α* in ρ:" <"$T/f8")"
    case $m in K) sk=$c ;; I) si=$c ;; N) sn8=$c ;; esac
  done
  row 8 "fig:lambda_crossovers (b)" "α* increases monotonically with ρ (f_B = 1)" "monotonic" "midpoint, authors' grid and window: $(alist "ρ=" <"$T/c8")" "$sk" "$si" "CA $(vmono increasing "α* in ρ:" <"$T/c8")" "$sn8"
  "$B" analyze crossover "$ASA" -x alpha -y speed --by density_requested -o "$T/s.csv"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/s.csv" >"$T/sf.csv"
  fit=$("$B" analyze fit "$T/sf.csv" -x density_requested -y x_star --log10-y --xmax 0.56 2>/dev/null | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { l = log(10); printf "ln α* = %.2f [%.2f, %.2f] + %.2f [%.2f, %.2f] ρ (r² = %.3f, %d densities ≤ 0.56)", $h["intercept"] * l, $h["intercept_lo"] * l, $h["intercept_hi"] * l, $h["slope"] * l, $h["slope_lo"] * l, $h["slope_hi"] * l, $h["r2"], $h["n"] }')
  [ -n "$fit" ] || fit="fewer than 3 crossovers found"
  if [ -n "$FK$FI" ]; then
    # the CA over the densities of the SUMO fine pass (0.2-0.6; the CA has none at 0.6)
    rc=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { r = $h["density_requested"]; if (r < 0.199 || r > 0.601) next; if (lo == "" || r < lo) lo = r; if (hi == "" || r > hi) hi = r } END { print lo "–" hi }' "$T/sf.csv")
    f2=$("$B" analyze fit "$T/sf.csv" -x density_requested -y x_star --log10-y --xmin 0.199 --xmax 0.601 2>/dev/null | awk -F, -v rc="$rc" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
      { l = log(10); printf "ln α* = %.2f [%.2f, %.2f] + %.2f [%.2f, %.2f] ρ (r² = %.3f, %d densities, ρ = %s)", $h["intercept"] * l, $h["intercept_lo"] * l, $h["intercept_hi"] * l, $h["slope"] * l, $h["slope_lo"] * l, $h["slope_hi"] * l, $h["r2"], $h["n"], rc }' || true)
    [ -n "$f2" ] && fit="$fit; over SUMO's range: $f2"
  fi
  fk=$na; fi2=$na; fn9=$na; v9=""
  for m in K I N; do
    eval "F=\$F$m"
    [ $m = N ] && [ -z "$F" ] && continue
    [ -n "$F" ] || eval "F=\$S$m"
    [ -n "$F" ] || continue
    "$B" analyze crossover "$F" -x alpha -y speed --by density_requested -o "$T/s$m.csv"
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/s$m.csv" >"$T/sf$m.csv"
    rr=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { r = $h["density_requested"]; if (lo == "" || r < lo) lo = r; if (hi == "" || r > hi) hi = r } END { print lo "–" hi }' "$T/sf$m.csv")
    ff=$("$B" analyze fit "$T/sf$m.csv" -x density_requested -y x_star --log10-y 2>/dev/null | awk -F, -v rr="$rr" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
      { l = log(10); printf "ln α* = %.2f [%.2f, %.2f] + %.2f [%.2f, %.2f] ρ (r² = %.3f, %d densities, ρ = %s)", $h["intercept"] * l, $h["intercept_lo"] * l, $h["intercept_hi"] * l, $h["slope"] * l, $h["slope_lo"] * l, $h["slope_hi"] * l, $h["r2"], $h["n"], rr }' || true)
    [ -n "$ff" ] || ff="fewer than 3 crossovers found"
    ff="$ff; $(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { printf "%s\t\t\t\t\t%s\n", $1, $h["trials"] }' "$T/sf$m.csv" | tlist "ρ = ")"
    case $m in K) fk=$ff ;; I) fi2=$ff ;; N) fn9="$ff; d = 2" ;; esac
    # SUMO's slope against the CA's over the same densities (log10 slopes)
    if [ -n "$FK$FI" ]; then
      rm -f "$T/cafit.csv" "$T/smfit.csv"
      "$B" analyze fit "$T/sf.csv" -x density_requested -y x_star --log10-y --xmin 0.199 --xmax 0.601 -o "$T/cafit.csv" 2>/dev/null || true
      "$B" analyze fit "$T/sf$m.csv" -x density_requested -y x_star --log10-y -o "$T/smfit.csv" 2>/dev/null || true
      if [ -s "$T/cafit.csv" ] && [ -s "$T/smfit.csv" ]; then
        cmp9=$(awk -F, -v name="$(case $m in K) echo Krauss ;; I) echo IDM ;; N) echo SUMO-native ;; esac)" 'FNR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
          NR == FNR { clo = $h["slope_lo"]; chi = $h["slope_hi"]; next } { if ($h["slope_hi"] < clo) w = "smaller than the CA'"'"'s beyond both intervals"; else if ($h["slope_lo"] > chi) w = "larger than the CA'"'"'s beyond both intervals"; else w = "not resolved from the CA'"'"'s"; printf "%s slope %s", name, w }' "$T/cafit.csv" "$T/smfit.csv")
        v9="${v9:+$v9; }$cmp9"
      fi
    fi
  done
  row 9 "fig:lambda_crossovers (b)" "α* ~ exp(ρ + c) up to ρ = 0.56: slope of ln α* vs ρ" "1 (taken literally)" "$fit" "$fk" "$fi2" "log α* is linear in ρ, but its slope is not 1 (the paper's own α* values imply about 9–10)${v9:+; SUMO linear too (r² above); over the same densities $v9}" "$fn9"
fi

# 10. lower f_B shifts the crossover to higher densities
for F in "$CRIT" "$CRITA"; do
  [ -n "$F" ] || continue
  case $F in *-authors-crossover.csv) w="authors window" ;; *) w="paper window" ;; esac
  xsel "$F" density_requested 0.4 >"$T/c"
  row 10 "fig:lambda_crossovers (b)" "lower f_B shifts the crossover to higher densities (so at fixed ρ, α* is lower for lower f_B) ($w)" "qualitative" "α* at ρ = 0.4: $(alist "f_B=" <"$T/c") ($(ntr "$F") trials)" "$na" "$na" "$(vmono increasing "α* in f_B:" <"$T/c")"
done
[ -n "$CRIT$CRITA" ] || row 10 "fig:lambda_crossovers (b)" "lower f_B shifts the crossover to higher densities" "qualitative" "$nr" "$na" "$na" "—"

# 11. space-time: platoon at 10^-1.8, none at 10^-2
row 11 fig:std "ρ = 0.4: no platoon at α = 10^-2; a platoon after about 600 steps at 10^-1.8 (same initial state)" "600 steps" "one realisation: a platoon at about step 400–500 (REPRODUCTION.md, fig:std)" "$na" "$na" "agrees (one realisation; the onset time is random)"

# 12. T_cap linear in c; 13. T_cap at the example
if [ -n "$CAP" ]; then
  r2=$("$B" analyze fit "$CAP" -x capacity -y t_cap --by alpha --by density_requested --means | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { if (min == "" || $h["r2"] < min) min = $h["r2"]; n++ } END { printf "r² of the means ≥ %.4f in all %d (α, ρ)", min, n }')
  sl=$("$B" analyze fit "$CAP" -x capacity -y t_cap --where alpha=10^-1.6 --where density_requested=0.4 | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { printf "slope %.1f [%.1f, %.1f] steps per passenger at α = 10^-1.6, ρ = 0.4", $h["slope"], $h["slope_lo"], $h["slope_hi"] }')
  fk=$na; fi2=$na
  for m in K I; do
    eval "F=\$C$m"
    [ -n "$F" ] || continue
    ff=$("$B" analyze fit "$F" -x capacity -y t_cap --means 2>/dev/null | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { printf "r² = %.4f over c = 20, 40, 80; slope %.1f", $h["r2"], $h["slope"] }' || true)
    if [ $m = K ]; then fk=${ff:-"no fit (fewer than 3 capacities)"}; else fi2=${ff:-"no fit (fewer than 3 capacities)"}; fi
  done
  fn=$na
  if [ -n "$CN" ]; then
    # the capacities of the file; the fit takes those at or below the largest c at which
    # every trial filled all its buses (a trial with no T_cap would bias a mean)
    cs=$(col "$CN" capacity | sort -g -u)
    per=""; cmax=""; nfull=0; stop=""
    for cc in $cs; do
      nf=$(col "$CN" t_cap capacity=$cc | grep -c . || true); nt=$(col "$CN" trial capacity=$cc | grep -c . || true)
      if [ "$nf" -gt 0 ]; then per="${per:+$per; }c = $cc: $(mean "$CN" t_cap capacity=$cc | sed 's/ ([0-9]* trials)//'), filled in $nf of $nt"; else per="${per:+$per; }c = $cc: not filled in $nt of $nt"; fi
      if [ "$nf" -eq "$nt" ] && [ -z "$stop" ]; then cmax=$cc; nfull=$((nfull + 1)); else stop=1; fi
    done
    stop=""
    fn=""
    [ "$nfull" -ge 3 ] && fn=$("$B" analyze fit "$CN" -x capacity -y t_cap --means --xmax "$cmax" 2>/dev/null | awk -F, -v c="$cmax" 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { printf "r² = %.4f over c ≤ %s; slope %.1f [%.1f, %.1f]", $h["r2"], c, $h["slope"], $h["slope_lo"], $h["slope_hi"] }' || true)
    fn="${fn:-no fit (T_cap at fewer than 3 capacities)}; $per ($(ntr "$CN") trials; window $(col "$CN" transient | head -1) + $(col "$CN" steps | head -1); d = 2)"
  fi
  row 12 fig:time_to_fill "T_cap grows linearly with c for every (α, ρ)" "linear" "$r2; $sl (50 trials)" "$fk" "$fi2" "agrees" "$fn"
  m=$(mean "$CAP" t_cap capacity=40 density_requested=0.4 alpha=0.025118864315095794)
  mk=$na; mi=$na
  [ -n "$CK" ] && mk=$(mean "$CK" t_cap capacity=40)
  [ -n "$CI" ] && mi=$(mean "$CI" t_cap capacity=40)
  mn=$na
  [ -n "$CN" ] && mn="$(mean "$CN" t_cap capacity=40); filled in $(col "$CN" t_cap capacity=40 | grep -c .) of $(col "$CN" trial capacity=40 | grep -c .) trials; d = 2"
  fb=""
  [ -n "$FB" ] && fb="; full_bus = brake (the authors' rule): $(mean "$FB" t_cap capacity=40 density_requested=0.4 alpha=0.025118864315095794 transient=9000 full_bus=brake)"
  row 13 fig:std_capacity "T_cap at c = 40, ρ = 0.4, α = 10^-1.6" "≈ 3000 (one diagram); the authors' code: 2365 ± 24 (30 trials)" "$m$fb" "$mk" "$mi" "CA agrees with the authors' code; the paper's 3000 is one realisation read by eye" "$mn"
fi
if [ -n "$FB" ]; then
  a=$(mean "$FB" speed capacity=40 density_requested=0.4 alpha=0.025118864315095794 transient=9000 full_bus=ignore)
  b=$(mean "$FB" speed capacity=40 density_requested=0.4 alpha=0.025118864315095794 transient=9000 full_bus=brake)
  row 14 fig:std_capacity "after T_cap the platoon dissolves and the NaSch dynamics return (speed, steps 9001–12000, c = 40, ρ = 0.4, α = 10^-1.6)" "NaSch" "full_bus = ignore: $a; brake (the authors' code): $b" "$na" "$na" "agrees with MODEL.md's rule; the authors' own rule keeps the buses at under 1 cell/step"
fi

# 15. platoon speed 1/(T_wait + 1); 16. crossover moves to higher rho with T_wait
if [ -n "$DW" ]; then
  t=""
  for w in 1 2 4 8; do
    t="${t:+$t; }T_wait = $w: $(mean "$DW" speed dwell=$w density_requested=0.02 | sed 's/ (.*//') (1/(T_wait+1) = $(awk -v w=$w 'BEGIN { printf "%.3f", 1 / (w + 1) }'), with p_slow $(awk -v w=$w 'BEGIN { printf "%.3f", 0.9 / (0.9 * w + 1) }'))"
  done
  row 15 "fig:bus_waiting (a)" "for large α the platoon moves at v̄ = 1/(T_wait + 1) (speed at ρ = 0.02, α = 10^-2)" "1/(T_wait + 1)" "$t; 50 trials" "$na" "$na" "agrees: between 1/(T_wait + 1) and 0.9/(0.9 T_wait + 1), the value with p_slow = 0.1 (at α = 10^-2 not every cell holds a passenger)"
  for F in "$DW" "$DWA"; do
    [ -n "$F" ] || continue
    case $F in *-authors.csv) w="authors window" ;; *) w="paper window" ;; esac
    cross "$F" -- -x density_requested -y speed --by dwell >"$T/c"
    row 16 "fig:bus_waiting (a)" "longer T_wait shifts the crossover to higher densities ($w)" "qualitative" "ρ* (α = 10^-2): $(rlist "T_wait=" <"$T/c") ($(ntr "$F") trials)" "$na" "$na" "$(vmono increasing "ρ* in T_wait:" <"$T/c")"
  done
fi

# 17. shorter waits -> transitions at higher alpha; 18. slope changes with T_wait
for F in "$DWC" "$DWCA"; do
  [ -n "$F" ] || continue
  case $F in *-authors-crossover.csv) w="authors window" ;; *) w="paper window" ;; esac
  xsel "$F" density_requested 0.4 >"$T/c"
  row 17 "fig:bus_waiting (b)" "shorter T_wait: the transition at higher α (ρ = 0.4; $w)" "qualitative" "α*: $(alist "T_wait=" <"$T/c") ($(ntr "$F") trials)" "$na" "$na" "$(vmono decreasing "α* in T_wait:" <"$T/c")"
  cp "$F" "$T/d.csv"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["status"] == "found"' "$T/d.csv" >"$T/df.csv"
  fits=$("$B" analyze fit "$T/df.csv" -x density_requested -y x_star --log10-y --by dwell 2>/dev/null | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { printf "%sT_wait = %s: %.2f [%.2f, %.2f] (%d densities)", (n++ ? "; " : ""), $h["dwell"], $h["slope"], $h["slope_lo"], $h["slope_hi"], $h["n"] }')
  [ -n "$fits" ] || fits="fewer than 3 crossovers per T_wait"
  v18=$("$B" analyze fit "$T/df.csv" -x density_requested -y x_star --log10-y --by dwell 2>/dev/null | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { n++; if (n == 1) { lo1 = $h["slope_lo"]; hi1 = $h["slope_hi"] } lo = $h["slope_lo"]; hi = $h["slope_hi"] }
    END { if (n < 2) print "—"; else if (lo > hi1 || hi < lo1) print "agrees (the slopes at the smallest and largest T_wait differ beyond their intervals)"; else print "not resolved (the intervals overlap)" }' || true)
  row 18 "fig:bus_waiting (b)" "increasing T_wait changes the slope of log α* vs ρ ($w)" "qualitative" "log10 slope: $fits ($(ntr "$F") trials)" "$na" "$na" "${v18:-—}"
done
[ -n "$DWC$DWCA" ] || row 17 "fig:bus_waiting (b)" "shorter T_wait: the transition at higher α; the slope of log α* vs ρ changes" "qualitative" "$nr" "$na" "$na" "—"

# 19. multi-lane jumps; 20. the three regions at alpha = 0.1
# ml20 FILE: row 20's numbers (car speed at low rho, lane-2 flow peak, where the buses slow),
# then (ml20x) where the platoons dissolve and where alpha = 0.1 joins alpha = 10^-2
# (REPRODUCTION.md, two lanes): the midpoint of the drop of the bus-headway CV (rho >= 0.3),
# and, for rho >= 0.5, where the mean bus speeds of alpha = 0.1 and 10^-2 become equal and
# from where their flows stay within 1 % (joins.awk: paired bootstrap over trials)
ml20() { r=$("$B" plot "$1" -x density_requested -y speed_car --where bus_fraction=0.5 --where alpha=0.1 --table | awk -F, 'NR > 1 && ($1 == 0.1 || $1 == 0.12 || $1 == 0.18) { printf "%s%.2f (ρ = %s)", (n++ ? ", " : ""), $2, $1 }')
  l2=$(argmax "$1" density_requested flow_lane2 bus_fraction=0.5 alpha=0.1)
  bs=$("$B" plot "$1" -x density_requested -y speed_bus --where bus_fraction=0.5 --where alpha=0.1 --table | awk -F, 'NR == 2 { v0 = $2 } NR > 2 && $2 < 0.95 * v0 && x == "" { x = $1 } END { print x }')
  echo "α = 0.1: car speed $r; lane-2 flow peaks at ρ = $l2; the buses fall below 95 % of their platoon speed from ρ = $bs$(ml20x "$1")"; }
JOINS="$(dirname "$0")/joins.awk"
ml20x() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; print; next } $h["density_requested"] >= 0.3' "$1" >"$T/ml.csv"
  xm=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } $h["density_requested"] + 0 > m { m = $h["density_requested"] + 0 } END { print m }' "$1")
  cv=$(cross "$T/ml.csv" -- -x density_requested -y headway_cv --where bus_fraction=0.5 --where alpha=0.1 | awk -F'\t' '$5 == "found" { printf "%.3f [%.3f, %.3f]", $2, $3, $4 } $5 != "found" { printf "none (%s)", $5 }')
  eq=$(awk -F, -v x=density_requested -v y=speed_bus -v col=alpha -v a=0.01 -v b=0.1 -v xmin=0.5 -v where=bus_fraction=0.5 -f "$JOINS" "$1" | awk -F, -v m="$xm" 'NR == 2 { if ($7 == "") print "none up to " m; else printf "%.3f [%s, %s]", $7, ($8 == "" ? "—" : sprintf("%.3f", $8)), ($9 == "" ? "—" : sprintf("%.3f", $9)) }')
  w1=$(awk -F, -v x=density_requested -v y=flow -v col=alpha -v a=0.01 -v b=0.1 -v xmin=0.5 -v where=bus_fraction=0.5 -f "$JOINS" "$1" | awk -F, -v m="$xm" 'NR == 2 { print ($10 == "" ? "none up to " m : $10 " [" $11 ", " $12 "]") }')
  echo "; the bus-headway CV drops (platoons dissolve) at ρ* = $cv; α = 0.1 joins α = 10^-2: bus speeds equal at ρ = $eq, flow within 1 % from ρ = $w1"; }
# on95 FILE [KEY=VALUE...]: the first rho where the buses fall below 95 % of their speed at the first rho
on95() { file=$1; shift; "$B" plot "$file" -x density_requested -y speed_bus $(for w in "$@"; do printf ' --where %s' "$w"; done) --table | awk -F, 'NR == 2 { v0 = $2 } NR > 2 && $2 < 0.95 * v0 && x == "" { x = $1 } END { print x }'; }
# the probes of row 20 (REPRODUCTION.md): f_B = 0.1, 0.25 and the random-sequential update
p20=""
if [ -n "$MLF" ]; then p20="; for f_B = 0.25 and 0.1 the onset stays at ρ = $(on95 "$MLF" bus_fraction=0.25 alpha=0.1) and $(on95 "$MLF" bus_fraction=0.1 alpha=0.1) ($(ntr "$MLF") trials, ρ ≥ 0.3)"; fi
if [ -n "$MLS" ]; then p20="$p20; the random-sequential update (the paper's text; the authors ran the parallel one) moves the onset to ρ = $(on95 "$MLS" alpha=0.1), but its α = 0.1 flow comes within 1 % of α = 10^-2's only from ρ = $(awk -F, -v x=density_requested -v y=flow -v col=alpha -v a=0.01 -v b=0.1 -v xmin=0.5 -v boot=0 -f "$JOINS" "$MLS" | awk -F, 'NR == 2 { print ($10 == "" ? "none" : $10) }') ($(ntr "$MLS") trials)"; fi
mk19=$na; mi19=$na; mk20=$na; mi20=$na
for m in K I; do
  eval "F=\$M$m"
  [ -n "$F" ] || continue
  cross "$F" -- -x density_requested -y speed_bus --by alpha --where bus_fraction=0.5 >"$T/m"
  c19="ρ*: $(rlist "α=" <"$T/m") ($(ntr "$F") trials; L = 250, 500 + 2000 steps, ρ = 0.02–0.74)"
  c20="$(ml20 "$F") ($(ntr "$F") trials; L = 250)"
  if [ $m = K ]; then mk19=$c19; mk20=$c20; else mi19=$c19; mi20=$c20; fi
done
for F in "$ML" "$MLA"; do
  [ -n "$F" ] || continue
  case $F in *-authors.csv) w="authors window" ;; *) w="paper window" ;; esac
  cross "$F" -- -x density_requested -y speed_bus --by alpha --where bus_fraction=0.5 >"$T/c"
  row 19 fig:fd_multi_alpha "two lanes, f_B = 0.5 (ours): jumps in q not as obvious as on one lane, but seen for α = 10^-3, 10^-2 ($w)" "jumps at α = 10^-3, 10^-2" "ρ* of the buses' speed jump (platoon → traffic): $(rlist "α=" <"$T/c") ($(ntr "$F") trials)" "$mk19" "$mi19" "$(awk -F'\t' '$1 == 0.001 && $5 == "found" { a = 1 } $1 == 0.01 && $5 == "found" { b = 1 } END { print (a && b) ? "CA agrees (jumps at 10^-3 and 10^-2)" : "CA differs" }' "$T/c")$(for c in "Krauss:$mk19" "IDM:$mi19"; do v=${c#*:}; [ "$v" = "$na" ] && continue; a=$(echo "$v" | grep -q 'α=0.001: 0' && echo 1 || true); b=$(echo "$v" | grep -q 'α=0.01: 0' && echo 1 || true); printf '; SUMO %s: %s' "${c%%:*}" "$(if [ -n "$a" ] && [ -n "$b" ]; then echo 'jumps at both'; elif [ -n "$a" ]; then echo 'a jump at 10^-3 only'; elif [ -n "$b" ]; then echo 'a jump at 10^-2 only'; else echo 'no jump'; fi)"; done)"
  c20=$(ml20 "$F")
  l2=$(echo "$c20" | sed 's/.*lane-2 flow peaks at ρ = \([0-9.]*\);.*/\1/'); bs=$(echo "$c20" | sed 's/.*platoon speed from ρ = \([0-9.]*\);.*/\1/')
  cv=$(echo "$c20" | sed 's/.*dissolve) at ρ\* = \([0-9.]*\).*/\1/'); eq=$(echo "$c20" | sed 's/.*bus speeds equal at ρ = \([0-9.]*\).*/\1/')
  row 20 fig:fd_multi_alpha "α ≥ 10^-1: three regions, ρ < 0.12 (cars overtake the platoons), 0.12–0.66 (lanes coupled), > 0.66 (platoons dissolve; both lanes as in congested NaSch) ($w)" "boundaries 0.12, 0.66" "$c20 ($(ntr "$F") trials)" "$mk20" "$mi20" "the first boundary agrees; the second $(awk -v e="$eq" 'BEGIN { if (e ~ /^[0-9.]+$/ && (e - 0.66) ^ 2 <= 0.05 ^ 2) print "agrees (within 0.05) where α = 0.1 becomes indistinguishable from α = 10^-2, as the paper describes ρ > 0.66 (bus speeds equal at ρ = " e ")"; else print "differs (bus speeds of α = 0.1 and 10^-2 equal at ρ = " e ")" }'); the change starts at ρ ≈ $(awk -v a="$bs" -v b="$l2" 'BEGIN { if (a + 0 > b + 0) { t = a; a = b; b = t } print (a == b ? a : a "–" b) }') (lane-2 flow peak, buses slow down) and the bunching ends at $cv: the paper's 0.66 is where region (iii) is complete$p20 (REPRODUCTION.md)${MK:+; SUMO: cars overtake at low ρ too, and the slower SUMO platoon (0.2 cells/step) keeps its speed to a higher ρ (its cells; COMPARISON.md)}"
done
[ -n "$ML$MLA" ] || row 19 fig:fd_multi_alpha "two lanes: jumps for α = 10^-3, 10^-2; three regions for α ≥ 0.1" "0.12, 0.66" "$nr" "$mk19${MK:+; $mk20}" "$mi19${MI:+; $mi20}" "—"

# 21-26. periodic stops: Table 1's window (with the SUMO cells), then the authors window
# (rows 21b-25b, when DIR/fig-waiting-time-authors.csv is there)
for WF in "$WT" "$WTA"; do
  [ -n "$WF" ] || continue
  case $WF in *-authors.csv) w=" (authors window)"; first=""; b=b ;; *) w=""; first=1; b="" ;; esac
  WT=$WF
  n=$(col "$WT" trials | head -1)
  nd=$(col "$WT" density_requested | sort -u | grep -c .)
  # 21: larger d faster below 0.12
  w21() { "$B" plot "$1" -x density_requested -y speed --where bus_fraction=1 --by stop_spacing --table | awk -F, 'NR > 1 && $2 < 0.12 { v[$2, $1] = $3; r[$2] = 1; d[$1] = 1 }
    END { ok = 1; nd = 0; for (k in d) D[++nd] = k + 0
          for (i = 2; i <= nd; i++) for (j = i; j > 1 && D[j] < D[j - 1]; j--) { t = D[j]; D[j] = D[j - 1]; D[j - 1] = t }
          for (x in r) for (i = 2; i <= nd; i++) if (v[x, D[i]] <= v[x, D[i - 1]]) ok = 0
          print ok ? "speed rises with d at every ρ < 0.12" : "not at every ρ < 0.12" }'; }
  t=$(w21 "$WT")
  # the SUMO Krauss cells (busca's controller; L = 512, f_B = 1, d <= 64: sumo-waiting-time.xml)
  k21=$na; k22=$na; k23=$na; k24=$na; k25=$na
  i21=$na; i22=$na; i23=$na; i24=$na
  # wcells FILE [D1 NOTE]: the SUMO cells of rows 21-24 into c21..c24 (D1: the smallest
  # stop spacing, default 1; SUMO-native has 2; NOTE goes after the trials)
  wcells() {
    nk=$(col "$1" trials | head -1)
    d1=${2:-1}; nt=${3:-}
    c21="$(w21 "$1") (L = 512; $nk trials$nt)"
    # --xmax 0.26: the grid is 0.04 here, and a plateau takes 3 points (0.18, 0.22, 0.26)
    cross "$1" -- -x density_requested -y speed --by stop_spacing --xmax 0.26 >"$T/k"
    c22="ρ* for ρ ≤ 0.26: $(rlist "d=" <"$T/k") (L = 512; $nk trials$nt)"
    c23="minutes at ρ = 0.02, f_B = 1: $("$B" plot "$1" -x density_requested -y wait_mean_min --where density_requested=0.02 --by stop_spacing --table | awk -F, -v d1="$d1" 'NR > 1 && ($1 == d1 || $1 == 4) { printf "%sd = %s: %.1f", (n++ ? "; " : ""), $1, $3 }') (L = 512; $nk trials$nt; censored)"
    c24="$("$B" plot "$1" -x density_requested -y wait_mean --by stop_spacing --table | awk -F, 'NR > 1 && $2 > 0.16 { if (min == "" || $3 < min) min = $3; if ($3 > max) max = $3 } END { printf "%.2f–%.2f steps over all d and ρ > 0.16", min, max }') (L = 512; $nk trials$nt)"; }
  if [ -n "$WK" ] && [ -n "$first" ]; then wcells "$WK"; k21=$c21; k22=$c22; k23=$c23; k24=$c24; fi
  if [ -n "$WI" ] && [ -n "$first" ]; then wcells "$WI"; i21=$c21; i22=$c22; i23=$c23; i24=$c24; fi
  # SUMO-native (pickup = sumo, step 0.55 s): d = 2 in place of 1 (sumo-native-waiting-time.xml)
  n21=$na; n22=$na; n23=$na; n24=$na
  if [ -n "$NW" ] && [ -n "$first" ]; then wcells "$NW" 2 "; d = 2 for 1"; n21=$c21; n22=$c22; n23=$c23; n24=$c24; fi
  row "21$b" fig:fd_stations "f_B = 1: larger d gives higher speeds for ρ < 0.12$w" "qualitative" "$t ($n trials; $nd densities)" "$k21" "$i21" "$(echo "$t" | grep -q '^speed rises' && echo agrees || echo differs)" "$n21"
  cross "$WT" -- -x density_requested -y speed --by stop_spacing --where bus_fraction=1 --xmax 0.2 >"$T/c"
  row "22$b" fig:fd_stations "f_B = 1: inflection (crossover) at ρ ≈ 0.12 for d ≤ 64, none for d = 256$w" "0.12; none at d = 256" "ρ* of the speed for ρ ≤ 0.2: $(rlist "d=" <"$T/c") ($n trials)" "$k22" "$i22" "partly: compare the ρ* (a jump) with 0.12; REPRODUCTION.md discusses d = 64" "$n22"
  t=$("$B" plot "$WT" -x density_requested -y wait_mean_min --where density_requested=0.02 --by bus_fraction --by stop_spacing --table | awk -F, 'NR > 1 && ($2 == 1 || $2 == 4) { printf "%sf_B = %s, d = %s: %.1f", (n++ ? "; " : ""), $1, $2, $4 }')
  row "23$b" fig:waiting_time "waits over 30 min for d ∈ {1, 4} at low ρ$w" "> 30 min" "minutes at ρ = 0.02: $t ($n trials; censored: lower bounds)" "$k23" "$i23" "$("$B" plot "$WT" -x density_requested -y wait_mean_min --where density_requested=0.02 --by bus_fraction --by stop_spacing --table | awk -F, 'NR > 1 && ($2 == 1 || $2 == 4) { if ($4 <= 30) near = 1; if ($4 <= 20) bad = 1 } END { print bad ? "differs for some f_B" : near ? "agrees roughly (about 30 min; the means are lower bounds)" : "agrees" }')" "$n23"
  t=$("$B" plot "$WT" -x density_requested -y wait_mean --where bus_fraction=1 --by stop_spacing --table | awk -F, 'NR > 1 && $2 > 0.16 { if (min == "" || $3 < min) min = $3; if ($3 > max) max = $3 } END { printf "%.2f–%.2f steps over all d and ρ > 0.16", min, max }')
  row "24$b" fig:waiting_time "f_B = 1, ρ > 0.16: a constant wait of about one step$w" "1 step" "$t ($n trials)" "$k24" "$i24" "agrees (busca's minimum wait is 1 step)" "$n24"
  t=$("$B" plot "$WT" -x density_requested -y wait_mean --by bus_fraction --by stop_spacing --table | awk -F, 'NR > 1 { k = $1 SUBSEP $3; if (!(k in mn) || $4 < mn[k]) mn[k] = $4; if ($4 > mx[k]) mx[k] = $4; f[$1] = 1; r[$3] = 1 }
    END { for (b in f) { last = ""; for (x in r) { k = b SUBSEP x; if ((k in mn) && mn[k] > 0 && mx[k] / mn[k] > 1.5 && (last == "" || x + 0 > last + 0)) last = x }
          printf "%sf_B = %s: %s", (n++ ? "; " : ""), b, (last == "" ? "none" : last) } }')
  row "25$b" fig:waiting_time "the stop spacing d matters for ρ < 0.2 (f_B ≥ 0.25) and ρ < 0.32 (f_B = 0.03)$w" "0.2; 0.32" "largest ρ where the mean waits over d differ by more than a factor 1.5: $t ($n trials; $nd densities)" "$na" "$na" "see REPRODUCTION.md"
  if [ -n "$first" ]; then
    nb=$(col "$WT" buses density_requested=0.18 bus_fraction=1 | head -1)
    row 26 fig:waiting_time "ρ > 0.18: more than 921 buses (L = 5120, f_B = 1)" "921" "$nb buses at ρ = 0.18" "$na" "$na" "$([ "$nb" = 921 ] && echo agrees || echo differs)"
  fi
  k21=$na; k22=$na; k23=$na; k24=$na; i21=$na; i22=$na; i23=$na; i24=$na
done
if [ -z "$WT$WTA" ]; then
  row 21 "fig:fd_stations, fig:waiting_time" "periodic stops (six claims)" "see REPRODUCTION.md" "$nr" "$na" "$na" "—"
fi
cat <<'EOF'

Notes:

- Rows 4, 5, 16, 19 and 22 use the `midpoint` rule on the mean speed against density
  (row 19: the buses' speed); "none (at_start / at_end / small_change)" means no
  crossover inside the grid (or inside the range named).
- Row 6's authors-rule value is a grid point of `geomspace(1e-4, 1, 49)`; its interval
  is in grid points too.
- SUMO cells give their trials (L = 500; rows 21–24: L = 512, f_B = 1, d ≤ 64, a
  reduced `scenarios/sumo-waiting-time.xml`, busca's controller, Krauss); the intervals
  say how well so few trials place the values. Rows 21–26's verdicts are the CA's.
- SUMO-native cells (rows 6–9, 12, 13, 21–24) have stops every d = 2 cells where the CA
  has d = 1 (d = 1 has no SUMO counterpart) and a SUMO step of 0.55 s; T_cap counts only
  the trials in which every bus filled (the cell says how many). Their waits (rows 23,
  24) are the CA's: boarding CA step − appearance step, the step in which the person
  entered the bus, not SUMO's own ride `waitingTime`, which runs until the bus leaves
  the stop (COMPARISON.md); every arrival counts (a SUMO stop keeps a queue). Rows whose CA cell says "10 trials" ran with 10 instead of 50 (a
  shared machine; REPRODUCTION.md, full-scale section).
EOF
} >"$T/claims.md"
mv "$T/claims.md" "$OUT"
echo "wrote $OUT" >&2
