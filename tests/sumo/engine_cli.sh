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
  sleep 1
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
*)
  fail "unknown case $CASE"
  ;;
esac
[ "$fails" -eq 0 ]
