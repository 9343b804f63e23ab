#!/bin/sh
# cosim_golden.sh BUSCA WORKDIR GOLDEN [--write] - the controller's rows and
# per-step records (--timeseries) on configurations that exercise each rule
# (one and two lanes, d = 1 and d > 1, capacity, dwell, SUMO steps of 1.65 and
# 0.55 s, SUMO's own pickup), compared byte for byte with GOLDEN: the
# controller's reads may change, what it measures may not. GOLDEN holds the
# SUMO version it was made with; another SUMO version skips (77), as its
# trajectories differ. --write makes GOLDEN afresh (after a deliberate change
# of the rules, never to make the test pass).
set -u
B=$1 W=$2 G=$3 MODE=${4:-}
. "$(dirname "$0")/sumo_cli_lib.sh"
version=$(sumo --version 2>/dev/null | head -1)
run() { # run NAME ARGS...: rows and per-step records of one configuration
  name=$1
  shift
  "$B" sumo --seed 7 --trials 2 "$@" -o "$W/$name.csv" --timeseries "$W/$name.ts.csv" \
    2>"$W/$name.err" || fail "$name: busca sumo $*: $(cat "$W/$name.err")"
  echo "== $name: $*"
  cat "$W/$name.csv" "$W/$name.ts.csv"
}
{
  echo "# $version"
  run one_lane --cells 300 --density 0.2 --alpha 0.05 --transient 40 --steps 120
  run one_lane_d3_cap --cells 300 --density 0.25 --alpha 0.08 --stop-spacing 3 --capacity 3 \
    --dwell 2 --transient 30 --steps 90 --step-length 0.55
  run two_lanes --cells 300 --lanes 2 --density 0.3 --bus-fraction 0.5 --alpha 0.1 \
    --transient 40 --steps 120
  run two_lanes_d2_cap --cells 300 --lanes 2 --density 0.3 --bus-fraction 0.5 --alpha 0.1 \
    --stop-spacing 2 --capacity 4 --transient 30 --steps 90 --step-length 0.55
  run three_lanes_no_change --cells 200 --lanes 3 --density 0.3 --alpha 0.05 --p-lane 0 \
    --transient 20 --steps 80
  run pickup_sumo --cells 300 --density 0.2 --alpha 0.05 --stop-spacing 4 --capacity 5 \
    --pickup sumo --step-length 0.55 --transient 20 --steps 80
} >"$W/rows.txt"
if [ "$MODE" = --write ]; then
  [ "$fails" -eq 0 ] && cp "$W/rows.txt" "$G"
  [ "$fails" -eq 0 ]
  exit
fi
if [ "$(head -1 "$G")" != "# $version" ]; then
  echo "skipped: $G was made with $(head -1 "$G"), this is $version" >&2
  exit 77
fi
if ! cmp -s "$G" "$W/rows.txt"; then
  fail "rows differ from $G:"
  diff "$G" "$W/rows.txt" | head -20 >&2
fi
[ "$fails" -eq 0 ]
