#!/bin/sh
# netsim_cli.sh BUSCA CASE WORKDIR NETDIR SCENARIOS - `busca sumo -c` cases:
# the generated ring's kept .sumocfg gives the ring's row, the hand-made
# scenario (NETDIR: built by the fixture sumo_netsim_network) end to end,
# one-line errors for bad scenarios, and SUMO's Adlershof network with the
# bus lines of scenarios/adlershof.
set -u
B=$1 CASE=$2 W=$3 N=$4 S=$5
. "$(dirname "$0")/sumo_cli_lib.sh"

# same_row RING.csv C.csv: every column both fill is the same bytes; the
# interpolated headways to 1e-12 (see the README: ring vs odometer coordinates)
same_row() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
ring = list(csv.DictReader(open(sys.argv[1])))
gen = list(csv.DictReader(open(sys.argv[2])))
assert len(ring) == len(gen) > 0, (len(ring), len(gen))
near = {"headway_mean", "headway_cv"}
for a, b in zip(ring, gen):
    both = [k for k in a if k in b and a[k] != "" and b[k] != ""]
    assert len(both) >= 30, both
    for k in both:
        if k in near:
            x, y = float(a[k]), float(b[k])
            assert abs(x - y) <= 1e-12 * abs(x), (k, a[k], b[k])
        else:
            assert a[k] == b[k], (k, a[k], b[k])
    empty = [k for k in a if b.get(k) == "" and a[k] != ""]
    # p_slow and update are empty in both (CA-only); the ring row has sigma
    # and pickup (busca), which a -c run of a scenario of its own leaves empty
    assert set(empty) == {"cells", "lanes", "vmax", "density_requested",
                          "bus_fraction", "arrivals", "stop_spacing", "p_lane",
                          "full_bus", "sigma", "pickup"}, empty
PY
}

case $CASE in
help)
  "$B" sumo --help >"$W/help" || fail "--help exit status"
  grep -q -- "-c SCENARIO.sumocfg" "$W/help" || fail "busca sumo --help does not mention -c"
  "$B" sumo -c x --help >"$W/help2" || fail "-c --help exit status"
  for w in --sidewalk --waiting --rates --arrivals-per-hour --replace-stops --bus-types --lines \
    --stops --keep-files --headway-stop "Exit status"; do
    grep -q -- "$w" "$W/help2" || fail "-c --help does not mention $w"
  done
  ;;
ring_row)
  # d = 1: passengers anywhere (the kept scenario has no busStops: lane cells)
  "$B" sumo --cells 150 --density 0.25 --alpha 0.05 --transient 50 --steps 200 --trials 1 \
    --keep-files "$W/k1" -o "$W/ring1.csv" 2>"$W/err" || fail "ring run: $(cat "$W/err")"
  [ -s "$W/k1/ring.sumocfg" ] || fail "no ring.sumocfg kept"
  "$B" sumo -c "$W/k1/ring.sumocfg" --sidewalk lanes --alpha 0.05 --transient 50 --steps 200 \
    -o "$W/c1.csv" 2>"$W/err" || fail "-c run: $(cat "$W/err")"
  same_row "$W/ring1.csv" "$W/c1.csv" || fail "d = 1: -c row differs from the ring's"
  # d = 5: the ring's busStops, one passenger each
  "$B" sumo --cells 150 --density 0.25 --alpha 0.1 --stop-spacing 5 --dwell 2 --capacity 8 \
    --transient 50 --steps 200 --step-length 0.55 --keep-files "$W/k5" -o "$W/ring5.csv" \
    2>"$W/err" || fail "ring run d = 5: $(cat "$W/err")"
  "$B" sumo -c "$W/k5/ring.sumocfg" --waiting cell --alpha 0.1 --dwell 2 --capacity 8 \
    --transient 50 --steps 200 -o "$W/c5.csv" 2>"$W/err" || fail "-c run d = 5: $(cat "$W/err")"
  same_row "$W/ring5.csv" "$W/c5.csv" || fail "d = 5: -c row differs from the ring's"
  # plain SUMO runs the kept files for the whole run: no vehicle arrives
  (cd "$W/k1" && sumo -c ring.sumocfg --duration-log.statistics --no-step-log >"$W/plain" 2>&1) ||
    fail "plain sumo -c ring.sumocfg: $(tail -3 "$W/plain")"
  grep -q "Running: 37" "$W/plain" || fail "plain SUMO: want 37 vehicles running at the end: $(grep -A4 Vehicles "$W/plain")"
  ;;
cross)
  "$B" sumo -c "$N/cross.sumocfg" --alpha 0.05 --transient 100 --steps 400 --trials 2 \
    --stops "$W/stops.csv" --fcd "$W/c.fcd.xml" --keep-files "$W/keep" -o "$W/c.csv" \
    2>"$W/err" || fail "cross run: $(cat "$W/err")"
  python3 - "$W/c.csv" "$W/stops.csv" <<'PY' || fail "cross outputs"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["trial"] for r in rows] == ["0", "1"], rows
for r in rows:
    assert r["model"] == "sumo" and r["car_following"] == "Krauss" and r["step_length"] == "0.55", r
    assert r["cells"] == "" and r["alpha"] == "0.05" and r["waiting"] == "queue", r
    assert int(r["boarded"]) > 0 and int(r["buses_departed"]) > 0 and int(r["buses_arrived"]) > 0, r
    assert r["places"] == "3" and r["teleports"] == "0", r
assert rows[0]["boarded"] != rows[1]["boarded"] or rows[0]["flow"] != rows[1]["flow"]
stops = list(csv.DictReader(open(sys.argv[2])))
assert [(s["trial"], s["stop"]) for s in stops] == [(t, x) for t in "01" for x in ("a1", "b1", "shared")], stops
for s in stops:
    assert s["lane"] in ("WJ_0", "SJ_0", "JE_0") and int(s["bus_passings"]) > 0, s
    assert float(s["headway_mean"]) > 0 and s["headway_cv"] != "", s
shared = [s for s in stops if s["stop"] == "shared"][0]
assert int(shared["bus_passings"]) > int(stops[0]["bus_passings"]), "both lines pass shared"
PY
  grep -q '<fcd-export' "$W/c.fcd.xml" && grep -q '</fcd-export>' "$W/c.fcd.xml" || fail "FCD"
  grep -q 'personNumber="[1-9]' "$W/c.fcd.xml" || fail "FCD: no bus with a load (personNumber)"
  ls "$W" | grep -q 'tmp' && fail "temporary files left: $(ls "$W")"
  [ -s "$W/keep/scenario.sumocfg" ] || fail "no scenario.sumocfg kept"
  (cd "$W/keep" && sumo -c scenario.sumocfg --no-step-log >"$W/plain" 2>&1) ||
    fail "plain sumo -c scenario.sumocfg: $(tail -3 "$W/plain")"
  # --sidewalk lanes: the row's headways are those of the --headway-stop cell
  "$B" sumo -c "$N/cross.sumocfg" --sidewalk lanes --alpha 0.002 --transient 0 --steps 300 \
    --headway-stop WJ_0@198 --stops "$W/cells.csv" -o "$W/cells_row.csv" 2>"$W/err" ||
    fail "lanes run: $(cat "$W/err")"
  python3 - "$W/cells_row.csv" "$W/cells.csv" <<'PY' || fail "lanes: the row's headways are not WJ_0@198's"
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
cell = [s for s in csv.DictReader(open(sys.argv[2])) if s["stop"] == "WJ_0@198"][0]
assert row["sidewalk"] == "lanes" and row["waiting"] == "cell", row
assert int(cell["headways"]) > 0, cell
for k in ("headways", "headway_mean", "headway_cv"):
    assert row["bus_" + k if k == "headways" else k] == cell[k], (k, row, cell)
PY
  # collisions are counted, not errors, with one warning line: the test
  # scenario's vTypes have SUMO's tau of 1 s, below a step of 1.65 s
  "$B" sumo -c "$N/cross.sumocfg" --step-length 1.65 --transient 10 --steps 300 \
    -o "$W/coll.csv" 2>"$W/err" || fail "1.65 s run: $(cat "$W/err")"
  grep -q "^busca sumo: warning: [0-9]* vehicles were in collisions (from realisation 0 on; column collisions): vehicle types need a tau of at least the step length, 1.65 s" "$W/err" &&
    [ "$(wc -l <"$W/err")" -eq 1 ] || fail "collision warning: $(cat "$W/err")"
  python3 -c 'import csv,sys; r=next(csv.DictReader(open(sys.argv[1]))); assert int(r["collisions"]) > 0, r' \
    "$W/coll.csv" || fail "no collisions counted at 1.65 s"
  # the same seed and trial give the same row (a second run of trial 0)
  "$B" sumo -c "$N/cross.sumocfg" --alpha 0.05 --transient 100 --steps 400 --trials 1 \
    -o "$W/again.csv" 2>"$W/err" || fail "second run: $(cat "$W/err")"
  python3 - "$W/c.csv" "$W/again.csv" <<'PY' || fail "trial 0 is not reproduced"
import csv, sys
a = next(csv.DictReader(open(sys.argv[1])))
b = next(csv.DictReader(open(sys.argv[2])))
diff = [k for k in a if a[k] != b[k] and k != "trials"]
assert not diff, [(k, a[k], b[k]) for k in diff]
PY
  # --net/--routes/--additional: the kept .sumocfg runs in plain SUMO too,
  # from another directory, to the run's end with the run's seed
  "$B" sumo --net "$N/cross.net.xml" --routes "$N/cross.rou.xml" --additional "$N/cross.add.xml" \
    --step-length 0.55 --replace-stops --transient 0 --steps 100 --keep-files "$W/kept" \
    -o "$W/n.csv" 2>"$W/err" || fail "--net run: $(cat "$W/err")"
  grep -q '<end value="166.650"/>' "$W/kept/scenario.sumocfg" ||
    fail "kept --net config: no end at 101 CA steps: $(cat "$W/kept/scenario.sumocfg")"
  (cd "$W" && sumo -c kept/scenario.sumocfg --no-step-log --duration-log.statistics >"$W/plain2" 2>&1) ||
    fail "plain sumo -c kept/scenario.sumocfg: $(tail -3 "$W/plain2")"
  grep -q "Simulation ended at time: 166.65" "$W/plain2" ||
    fail "plain SUMO did not run to the end: $(cat "$W/plain2")"
  # per-stop rates (per hour), a reference stop for the row's headways
  printf 'stop,rate\nshared,300\n' >"$W/rates.csv"
  "$B" sumo -c "$N/cross.sumocfg" --alpha 0 --rates "$W/rates.csv" --headway-stop shared \
    --transient 0 --steps 300 --stops "$W/r.csv" -o "$W/rr.csv" 2>"$W/err" ||
    fail "rates run: $(cat "$W/err")"
  python3 - "$W/rr.csv" "$W/r.csv" <<'PY' || fail "rates outputs"
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
stops = {s["stop"]: s for s in csv.DictReader(open(sys.argv[2]))}
assert row["alpha"] == "" and row["rates"].endswith("rates.csv"), row
assert stops["a1"]["spawned"] == "0" and stops["b1"]["spawned"] == "0", stops
assert stops["shared"]["alpha"] == "0.1375" and int(stops["shared"]["spawned"]) > 20, stops["shared"]
assert row["bus_headways"] == stops["shared"]["headways"], (row["bus_headways"], stops["shared"])
PY
  ;;
errors)
  expect_error 1 "no_such.sumocfg" -c "$W/no_such.sumocfg"
  printf '<configuration><input><net-file value="none.net.xml"/></input></configuration>\n' \
    >"$W/missing_net.sumocfg"
  expect_error 1 "net-file .*none.net.xml" -c "$W/missing_net.sumocfg"
  printf '<routes><vType id="car" vClass="passenger"/><flow id="f" type="car" from="WJ" to="JE" begin="0" end="100" period="10"/></routes>\n' \
    >"$W/cars.rou.xml"
  expect_error 1 "no buses: the scenario has no vehicle type of vClass bus" \
    --net "$N/cross.net.xml" --routes "$W/cars.rou.xml" --additional "$N/cross.add.xml" --steps 5
  expect_error 1 "bus type 'nosuch' does not exist" -c "$N/cross.sumocfg" --bus-types nosuch \
    --steps 5
  printf '<additional><busStop id="left" lane="JE_1" startPos="100" endPos="120"/></additional>\n' \
    >"$W/bad_lane.add.xml"
  expect_error 1 "busStop left is on lane JE_1, which buses may not use" \
    --net "$N/cross.net.xml" --routes "$N/cross.rou.xml" --additional "$W/bad_lane.add.xml" --steps 5
  printf '<additional><busStop id="a1" lane="WJ_0" startPos="180" endPos="200"/><busStop id="north" lane="NJ_0" startPos="100" endPos="120"/></additional>\n' \
    >"$W/unused.add.xml"
  expect_error 1 "busStop north (lane NJ_0) is on no bus's route" \
    --net "$N/cross.net.xml" --routes "$N/cross.rou.xml" --additional "$W/unused.add.xml" \
    --transient 100 --steps 10 -o "$W/unused.csv"
  [ ! -e "$W/unused.csv" ] || fail "a failed run left its CSV"
  expect_error 1 "no buses: no vehicle of --lines Z,Y departed" -c "$N/cross.sumocfg" \
    --lines Z,Y --transient 0 --steps 20
  expect_error 1 "--headway-stop nosuch: no such busStop" -c "$N/cross.sumocfg" --headway-stop nosuch \
    --steps 5
  # lane cells exist once a bus's route made them: checked at the end of the run
  expect_error 1 "--headway-stop WJ_0@200.5: no such place" -c "$N/cross.sumocfg" --sidewalk lanes \
    --headway-stop WJ_0@200.5 --transient 0 --steps 30 -o "$W/hw.csv"
  [ ! -e "$W/hw.csv" ] || fail "a failed run left its CSV"
  printf 'stop,alpha\nWJ_0@198,0.5\nJE_0@1,0.5\n' >"$W/cell_rates.csv"
  expect_error 1 "arrival rates: no place 'JE_0@1'" -c "$N/cross.sumocfg" --sidewalk lanes \
    --rates "$W/cell_rates.csv" --transient 0 --steps 30
  expect_error 1 "has no <busStop>" --net "$N/cross.net.xml" --routes "$N/cross.rou.xml" --steps 5
  printf '<configuration><input><net-file value="%s"/><route-files value="%s"/><additional-files value="%s"/></input><time><step-length value="0.1"/></time></configuration>\n' \
    "$N/cross.net.xml" "$N/cross.rou.xml" "$N/cross.add.xml" >"$W/step.sumocfg"
  expect_error 1 "step length 0.1 s does not divide a CA step" -c "$W/step.sumocfg" --steps 5
  printf 'stop,rate\nnowhere,60\n' >"$W/rates.csv"
  expect_error 1 "arrival rates: no busStop 'nowhere'" -c "$N/cross.sumocfg" --rates "$W/rates.csv" --steps 5
  printf 'name,rate\n' >"$W/bad_rates.csv"
  expect_error 1 "the header must be stop,rate" -c "$N/cross.sumocfg" --rates "$W/bad_rates.csv"
  # usage errors: exit 2
  expect_error 2 "--density does not apply with -c" -c "$N/cross.sumocfg" --density 0.2
  expect_error 2 "-c and --net exclude each other" -c "$N/cross.sumocfg" --net "$N/cross.net.xml"
  expect_error 2 "--waiting queue is for busStops" -c "$N/cross.sumocfg" --sidewalk lanes --waiting queue
  expect_error 2 "bad value 'kerb' for --sidewalk" -c "$N/cross.sumocfg" --sidewalk kerb
  expect_error 2 "bad value 0.1 for step_length" -c "$N/cross.sumocfg" --step-length 0.1
  expect_error 2 "--alpha and --arrivals-per-hour exclude" -c "$N/cross.sumocfg" --alpha 0.1 \
    --arrivals-per-hour 60
  expect_error 2 "unknown option '--nope'" -c "$N/cross.sumocfg" --nope
  ;;
adlershof)
  # SUMO's own network of Berlin-Adlershof with busca's two bus lines, small
  "$B" sumo -c "$S/adlershof/adlershof.sumocfg" --arrivals-per-hour 60 --transient 50 \
    --steps 250 --stops "$W/stops.csv" -o "$W/a.csv" 2>"$W/err" || fail "adlershof: $(cat "$W/err")"
  python3 - "$W/a.csv" "$W/stops.csv" <<'PY' || fail "adlershof outputs"
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert int(row["buses_departed"]) >= 3 and int(row["vehicles"]) > 100, row
assert int(row["boarded"]) > 10 and row["teleports"] == "0", row
stops = list(csv.DictReader(open(sys.argv[2])))
assert len(stops) == 10 and stops[0]["stop"] == "s01_ErnstRuskaUfer", [s["stop"] for s in stops]
assert sum(int(s["boarded"]) for s in stops) == int(row["boarded"])
assert all(int(s["bus_passings"]) > 0 for s in stops), [(s["stop"], s["bus_passings"]) for s in stops]
assert {s["line"] for s in stops} == {"1", "2"}
# --arrivals-per-hour 60: alpha = 60 x 1.65 / 3600 per stop and CA step
assert row["alpha"] == "0.0275" and {s["alpha"] for s in stops} == {"0.0275"}, row["alpha"]
PY
  # the kept .sumocfg (SUMO's own network by its absolute path) runs in plain SUMO
  "$B" sumo -c "$S/adlershof/adlershof.sumocfg" --transient 0 --steps 100 --keep-files "$W/keep" \
    -o "$W/k.csv" 2>"$W/err" || fail "adlershof --keep-files: $(cat "$W/err")"
  (cd "$W/keep" && sumo -c scenario.sumocfg --duration-log.statistics >"$W/plain" 2>&1) ||
    fail "plain sumo -c scenario.sumocfg: $(tail -3 "$W/plain")"
  grep -q "Simulation ended at time: 166.65" "$W/plain" || fail "plain SUMO: $(cat "$W/plain")"
  ;;
interrupt)
  # SIGINT or SIGTERM: exit 128 + signal, no output at all (not even a partial one)
  for sig in INT TERM; do
    # long enough never to end by itself (the scenario's vehicles are gone
    # after ~2000 steps; an empty network then steps fast, so many steps)
    "$B" sumo -c "$N/cross.sumocfg" --transient 0 --steps 100000000 -o "$W/i.csv" \
      --stops "$W/i-stops.csv" --fcd "$W/i.fcd.xml" 2>"$W/err" &
    pid=$!
    # signal once the run holds its outputs (created after the handlers are
    # installed), not after a guessed delay
    n=0
    while ! ls "$W" | grep -q '^i\.csv\.tmp\.' && [ $n -lt 600 ]; do sleep 0.1; n=$((n + 1)); done
    [ $n -lt 600 ] || fail "SIG$sig: the run never opened its output"
    kill -$sig $pid
    wait $pid
    rc=$?
    want=130
    [ $sig = TERM ] && want=143
    [ "$rc" = $want ] || fail "SIG$sig: exit $rc, wanted $want"
    grep -q "interrupted: no output written" "$W/err" || fail "SIG$sig: $(cat "$W/err")"
    ls "$W" | grep -q '^i\|^busca-' && fail "SIG$sig left files: $(ls "$W")"
  done
  ;;
gui_xvfb)
  # the same scenario in sumo-gui (libtraci, under a virtual display) gives the libsumo row
  command -v xvfb-run >/dev/null 2>&1 || { echo "SKIP: no xvfb-run (apt-get install xvfb xauth)"; exit 77; }
  xvfb-run -a "$B" sumo --gui --quit-on-end -c "$N/cross.sumocfg" --alpha 0.05 --transient 0 \
    --steps 60 -o "$W/gui.csv" 2>"$W/err" || fail "gui run: $(cat "$W/err")"
  "$B" sumo -c "$N/cross.sumocfg" --alpha 0.05 --transient 0 --steps 60 -o "$W/lib.csv" \
    2>"$W/err" || fail "libsumo run: $(cat "$W/err")"
  cmp -s "$W/gui.csv" "$W/lib.csv" || fail "sumo-gui row differs: $(diff "$W/gui.csv" "$W/lib.csv")"
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac
[ "$fails" -eq 0 ]
