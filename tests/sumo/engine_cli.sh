#!/bin/sh
# engine_cli.sh BUSCA CASE WORKDIR - `busca sweep` on grids of both model
# families (issue 6): the experiment engine (src/experiment) with CA points
# on threads and SUMO points in worker processes.
set -u
B=$1 CASE=$2 W=$3
. "$(dirname "$0")/sumo_cli_lib.sh"

# a small mixed grid: 2 models x 2 densities x 2 trials (CA and SUMO keys)
mixed() {
  cat >"$W/mixed.xml" <<XML
<busca-scenario name="mixed" seed="3" trials="2">
  <param key="cells" value="100"/>
  <param key="transient" value="20"/>
  <param key="steps" value="50"/>
  <param key="p_slow" value="0.2"/>
  <param key="sigma" value="0.3"/>
  <sweep key="model" values="ca IDM"/>
  <sweep key="density" values="0.1 0.2"/>
</busca-scenario>
XML
}

# sumo_grid N: N SUMO IDM realisations (N/2 points x 2 trials), small L
sumo_grid() {
  cat >"$W/idm.xml" <<XML
<busca-scenario name="idm" seed="5" trials="2">
  <param key="model" value="IDM"/>
  <param key="cells" value="${2:-100}"/>
  <param key="transient" value="${3:-30}"/>
  <param key="steps" value="${3:-60}"/>
  <sweep key="density" from="0.05" to="$(awk "BEGIN{print 0.05 + 0.05 * ($1 / 2 - 1)}")" step="0.05"/>
</busca-scenario>
XML
}

# rows_without_point A B: the same rows, ignoring the point column
no_point() { cut -d, -f1-3,5- "$1"; }

# no busca-worker / busca-sumo directory left in TMPDIR ($W)
no_temp_left() {
  left=$(ls -d "$W"/busca-worker.* "$W"/busca-sumo.* 2>/dev/null)
  [ -z "$left" ] || fail "$1: temporary directories left: $left"
}


# pickup grid (issue 7 pt 4): SUMO's own persons and stops beside busca's
# controller; small ring, d = 10, step 0.55 s (onDemand stops at 1.65 s
# halve the buses' speed, see busca_ptsim.h), no transient so that every
# arrival falls in the window: boarded + still_waiting = spawned
PU="--cells 200 --density 0.1 --stop-spacing 10 --alpha 0.05 --capacity 20 --transient 0 --steps 300 --seed 4 --trials 1"
pickup_grid() { # pickup_grid MODELS FILE
  cat >"$W/$2" <<XML
<busca-scenario name="pickup" seed="4" trials="1">
  <param key="cells" value="200"/>
  <param key="density" value="0.1"/>
  <param key="stop_spacing" value="10"/>
  <param key="alpha" value="0.05"/>
  <param key="capacity" value="20"/>
  <param key="transient" value="0"/>
  <param key="steps" value="300"/>
  <sumo step_length="0.55"/>
  <sweep key="model" values="$1"/>
  <sweep key="pickup" values="busca sumo"/>
</busca-scenario>
XML
}

case $CASE in
mixed_rows)
  # row k of a mixed grid is the row of the single run of point k
  mixed
  "$B" sweep "$W/mixed.xml" -o "$W/grid.csv" --jobs 2 -q 2>"$W/err" || fail "sweep: $(cat "$W/err")"
  C="--cells 100 --transient 20 --steps 50 --seed 3 --trials 2"
  for d in 0.1 0.2; do
    "$B" run $C --p-slow 0.2 --density $d -o "$W/ca_$d.csv" 2>"$W/err" || fail "run: $(cat "$W/err")"
    "$B" sumo $C --sigma 0.3 --model IDM --density $d -o "$W/idm_$d.csv" 2>"$W/err" ||
      fail "sumo: $(cat "$W/err")"
  done
  {
    no_point "$W/ca_0.1.csv"
    no_point "$W/ca_0.2.csv" | tail -n +2
    no_point "$W/idm_0.1.csv" | tail -n +2
    no_point "$W/idm_0.2.csv" | tail -n +2
  } >"$W/singles.csv"
  no_point "$W/grid.csv" >"$W/grid_np.csv"
  cmp -s "$W/singles.csv" "$W/grid_np.csv" || fail "grid rows differ from the single runs: $(diff "$W/singles.csv" "$W/grid_np.csv" | head -5)"
  # not-applicable columns are empty: CA rows sigma, SUMO rows p_slow and update
  python3 - "$W/grid.csv" <<'PY' || fail "not-applicable columns"
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    if r["model"] == "ca":
        assert r["sigma"] == "" and r["p_slow"] == "0.2" and r["update"] == "parallel", r
    else:
        assert r["car_following"] == "IDM" and r["sigma"] == "0.3", r
        assert r["p_slow"] == "" and r["update"] == "", r
PY
  no_temp_left mixed_rows
  ;;
jobs_bytes)
  # --jobs 1 and 2 give the same bytes: SUMO grid, mixed grid, CA grid
  sumo_grid 8
  mixed
  for f in idm mixed; do
    "$B" sweep "$W/$f.xml" -o "$W/${f}_1.csv" --jobs 1 -q 2>"$W/err" || fail "$f --jobs 1: $(cat "$W/err")"
    "$B" sweep "$W/$f.xml" -o "$W/${f}_2.csv" --jobs 2 -q 2>"$W/err" || fail "$f --jobs 2: $(cat "$W/err")"
    cmp -s "$W/${f}_1.csv" "$W/${f}_2.csv" || fail "$f: --jobs 1 and 2 differ"
    "$B" sweep "$W/$f.xml" --jobs 3 -q >"$W/${f}_3.csv" 2>"$W/err" || fail "$f stdout: $(cat "$W/err")"
    cmp -s "$W/${f}_1.csv" "$W/${f}_3.csv" || fail "$f: stdout with --jobs 3 differs"
  done
  [ "$(wc -l <"$W/idm_1.csv")" -eq 9 ] || fail "idm grid: not 8 rows"
  "$B" sweep "$W/mixed.xml" --model ca --p-slow 0.3 -j 1 -q -o "$W/ca1.csv" 2>"$W/err" && fail "a flag setting the swept model was accepted"
  grep -q -- "--model sets model, which .*mixed.xml:7 sweeps" "$W/err" || fail "swept-key message: $(cat "$W/err")"
  no_temp_left jobs_bytes
  ;;
worker_death)
  # a worker killed mid-run is an error naming the realisation; rerun resumes
  sumo_grid 8 300 300
  "$B" sweep "$W/idm.xml" -o "$W/ref.csv" --jobs 1 -q 2>"$W/err" || fail "reference: $(cat "$W/err")"
  "$B" sweep "$W/idm.xml" -o "$W/out.csv" --jobs 1 -q 2>"$W/err" &
  pid=$!
  worker=""
  for i in $(seq 1 100); do
    worker=$(pgrep -P $pid 2>/dev/null | head -1)
    [ -n "$worker" ] && break
    sleep 0.1
  done
  [ -n "$worker" ] || fail "no worker process seen"
  sleep 0.5
  kill -9 "$worker" 2>/dev/null
  wait $pid
  rc=$?
  [ "$rc" -eq 1 ] || fail "exit $rc after the worker died, wanted 1"
  grep -q "realisation [0-9]*: its worker process $worker was killed by signal 9" "$W/err" ||
    fail "message: $(cat "$W/err")"
  [ "$(wc -l <"$W/err")" -eq 1 ] || fail "not one line: $(cat "$W/err")"
  [ -z "$(pgrep -P $pid 2>/dev/null)" ] || fail "children left"
  no_temp_left worker_death
  "$B" sweep "$W/idm.xml" -o "$W/out.csv" --jobs 2 -q 2>"$W/err" || fail "rerun: $(cat "$W/err")"
  cmp -s "$W/ref.csv" "$W/out.csv" || fail "rerun after the worker died: bytes differ"
  no_temp_left worker_death_rerun
  ;;
interrupt)
  # SIGINT stops after the realisations in flight, keeps the .partial, no
  # worker or temporary directory left; a rerun gives the same bytes
  sumo_grid 8 300 300
  "$B" sweep "$W/idm.xml" -o "$W/ref.csv" --jobs 2 -q 2>"$W/err" || fail "reference: $(cat "$W/err")"
  "$B" sweep "$W/idm.xml" -o "$W/out.csv" --jobs 2 2>"$W/err" &
  pid=$!
  for i in $(seq 1 100); do
    [ -n "$(pgrep -P $pid 2>/dev/null)" ] && break
    sleep 0.1
  done
  # at once: on an idle machine the whole grid takes about a second
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" -eq 130 ] || fail "exit $rc after SIGINT, wanted 130 ($(cat "$W/err"))"
  grep -q "interrupted after" "$W/err" || fail "message: $(cat "$W/err")"
  [ -f "$W/out.csv.partial" ] || fail "no .partial kept"
  no_temp_left interrupt
  "$B" sweep "$W/idm.xml" -o "$W/out.csv" --jobs 1 -q 2>"$W/err" || fail "rerun: $(cat "$W/err")"
  cmp -s "$W/ref.csv" "$W/out.csv" || fail "resumed output differs"
  ;;
flags)
  mixed
  "$B" sweep "$W/mixed.xml" --trials 1 -q -o "$W/t1.csv" 2>"$W/err" || fail "--trials 1: $(cat "$W/err")"
  [ "$(wc -l <"$W/t1.csv")" -eq 5 ] || fail "--trials 1: not 4 rows"
  "$B" sweep "$W/mixed.xml" --density 0.3 -q 2>"$W/err" >/dev/null && fail "a flag on a swept key was accepted"
  grep -q -- "--density sets density, which" "$W/err" || fail "swept flag: $(cat "$W/err")"
  # one family: a setting it cannot honour is refused
  sumo_grid 4
  "$B" sweep "$W/idm.xml" --p-slow 0.3 -q 2>"$W/err" >/dev/null && fail "--p-slow accepted for SUMO"
  grep -q -- "--p-slow 0.3 applies to the CA only; SUMO's randomness is --sigma" "$W/err" ||
    fail "refusal: $(cat "$W/err")"
  "$B" sweep "$W/idm.xml" --dry-run >"$W/dry" 2>"$W/err" || fail "dry run: $(cat "$W/err")"
  grep -q "^density: 2 values: 0.05 0.1$" "$W/dry" || fail "dry run axis: $(cat "$W/dry")"
  grep -q "4 realisations (0 CA, 4 SUMO)" "$W/dry" || fail "dry run size: $(cat "$W/dry")"
  "$B" run --sigma 0.2 2>"$W/err" >/dev/null && fail "busca run --sigma accepted"
  grep -q -- "--sigma 0.2 applies to SUMO only; the CA's randomness is --p-slow" "$W/err" ||
    fail "busca run --sigma: $(cat "$W/err")"
  ;;
pickup_rows)
  # busca sumo --pickup sumo: one row, pickup=sumo, sane observables; the
  # grid over pickup gives the single runs' rows
  for pu in busca sumo; do
    "$B" sumo $PU --step-length 0.55 --pickup $pu -o "$W/$pu.csv" 2>"$W/err" ||
      fail "sumo --pickup $pu: $(cat "$W/err")"
  done
  python3 - "$W/busca.csv" "$W/sumo.csv" <<'PY' || fail "pickup rows"
import csv, math, sys
(b,), (s,) = (list(csv.DictReader(open(f))) for f in sys.argv[1:])
assert b["pickup"] == "busca" and s["pickup"] == "sumo", (b["pickup"], s["pickup"])
for r in (b, s):
    assert r["model"] == "sumo" and r["car_following"] == "Krauss" and r["step_length"] == "0.55", r
    spawned, boarded, left = int(r["spawned"]), int(r["boarded"]), int(r["still_waiting"])
    assert spawned > 50 and boarded > 0, r
    # every arrival is in the window (transient 0): it boarded or still waits
    assert boarded + left == spawned, (r["pickup"], boarded, left, spawned)
    assert 0 < float(r["speed_bus"]) <= 5, r
    assert 0 <= float(r["wait_mean"]) <= 300 and int(r["wait_max"]) <= 300, r
    assert 0 <= int(r["full_buses"]) <= int(r["buses"]) == 20, r
    assert int(r["bus_headways"]) > 0, r
# the same Bernoulli draws: SUMO queues every success, the CA's sidewalk
# drops one at an occupied stop cell (MODEL.md step 1)
assert int(s["spawned"]) >= int(b["spawned"]), (b["spawned"], s["spawned"])
PY
  pickup_grid Krauss grid.xml
  "$B" sweep "$W/grid.xml" -o "$W/grid.csv" --jobs 2 -q 2>"$W/err" || fail "sweep: $(cat "$W/err")"
  { no_point "$W/busca.csv"; no_point "$W/sumo.csv" | tail -n +2; } >"$W/singles.csv"
  no_point "$W/grid.csv" >"$W/grid_np.csv"
  cmp -s "$W/singles.csv" "$W/grid_np.csv" ||
    fail "pickup grid rows differ from the single runs: $(diff "$W/singles.csv" "$W/grid_np.csv" | head -5)"
  # resume identity: a .partial of pickup busca is not continued as pickup sumo
  head -2 "$W/busca.csv" >"$W/r.csv.partial"
  "$B" sumo $PU --step-length 0.55 --pickup sumo --trials 2 -o "$W/r.csv" --resume 2>"$W/err" &&
    fail "--resume of a pickup busca .partial as pickup sumo accepted"
  grep -q "column pickup is 'busca', this scenario has 'sumo'" "$W/err" || fail "resume: $(cat "$W/err")"
  no_temp_left pickup_rows
  ;;
pickup_mixed)
  # model ca Krauss x pickup busca sumo in one busca sweep: the CA points
  # leave pickup empty (and equal busca run's row), the SUMO points are
  # busca sumo's rows
  pickup_grid "ca Krauss" mixed.xml
  "$B" sweep "$W/mixed.xml" -o "$W/grid.csv" --jobs 2 -q 2>"$W/err" || fail "sweep: $(cat "$W/err")"
  [ "$(wc -l <"$W/grid.csv")" -eq 5 ] || fail "mixed pickup grid: not 4 rows"
  "$B" run $PU -o "$W/ca.csv" 2>"$W/err" || fail "run: $(cat "$W/err")"
  for pu in busca sumo; do
    "$B" sumo $PU --step-length 0.55 --pickup $pu -o "$W/$pu.csv" 2>"$W/err" ||
      fail "sumo --pickup $pu: $(cat "$W/err")"
  done
  {
    no_point "$W/ca.csv"; no_point "$W/ca.csv" | tail -n +2
    no_point "$W/busca.csv" | tail -n +2; no_point "$W/sumo.csv" | tail -n +2
  } >"$W/singles.csv"
  no_point "$W/grid.csv" >"$W/grid_np.csv"
  cmp -s "$W/singles.csv" "$W/grid_np.csv" ||
    fail "mixed pickup grid differs from the single runs: $(diff "$W/singles.csv" "$W/grid_np.csv" | head -5)"
  python3 - "$W/grid.csv" <<'PY' || fail "pickup column"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["pickup"] for r in rows] == ["", "", "busca", "sumo"], [r["pickup"] for r in rows]
PY
  no_temp_left pickup_mixed
  ;;
pickup_refusals)
  # a CA run refuses pickup sumo (accepts busca, the CA's own rules, and
  # leaves the column empty); pickup sumo needs d >= 2; bad values
  "$B" run --pickup sumo --steps 10 --transient 0 2>"$W/err" >"$W/out" && fail "busca run --pickup sumo accepted"
  grep -q -- "^busca run: --pickup sumo applies to SUMO only; the CA picks passengers up by its own rules (MODEL.md)$" "$W/err" ||
    fail "busca run --pickup sumo: $(cat "$W/err")"
  "$B" run --pickup busca --steps 10 --transient 0 -o "$W/ca.csv" 2>"$W/err" || fail "busca run --pickup busca: $(cat "$W/err")"
  python3 - "$W/ca.csv" <<'PY' || fail "CA row pickup"
import csv, sys
(r,) = csv.DictReader(open(sys.argv[1]))
assert r["pickup"] == "", r["pickup"]
PY
  expect_error 2 "bad value 'bus' for pickup: allowed is busca or sumo" --pickup bus
  expect_error 2 "pickup=sumo needs a stop spacing d >= 2: d = 1" --pickup sumo --steps 10
  pickup_grid Krauss grid.xml
  "$B" sweep "$W/grid.xml" --stop-spacing 1 -q 2>"$W/err" >"$W/out" && fail "sweep with pickup sumo at d = 1 accepted"
  grep -q "point 1 (model=Krauss, pickup=sumo): pickup=sumo needs a stop spacing d >= 2" "$W/err" ||
    fail "sweep d = 1: $(cat "$W/err")"
  pickup_grid ca grid_ca.xml
  "$B" sweep "$W/grid_ca.xml" --dry-run 2>"$W/err" >"$W/out" || fail "CA grid over pickup: $(cat "$W/err")"
  cat >"$W/ca_only.xml" <<XML
<busca-scenario name="ca" seed="4">
  <param key="stop_spacing" value="10"/>
  <param key="pickup" value="sumo"/>
</busca-scenario>
XML
  "$B" run "$W/ca_only.xml" 2>"$W/err" >"$W/out" && fail "a CA scenario with pickup sumo accepted"
  grep -q -- "--pickup sumo applies to SUMO only" "$W/err" || fail "CA scenario: $(cat "$W/err")"
  ;;
*)
  fail "unknown case $CASE"
  ;;
esac
[ "$fails" -eq 0 ]
