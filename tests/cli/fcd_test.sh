#!/bin/sh
# fcd_test.sh CASE BUSCA SOURCE_DIR - `busca run --fcd` and `busca fcd` as a
# user runs them. Each case prints what it checks and exits non-zero on the
# first failure (77 = skipped: a tool it needs is missing).
set -u
case_name=$1
B=$2
SRC=$3
DATA=$SRC/tests/data/fcd
. "$SRC/tests/cli/lib.sh"

# The CA run of the round trips: 2 lanes, half buses, 200 cells, 120
# measured steps after 40 (FCD of the whole run, timestep 0 = initial state).
ca_run() {
  "$B" run --cells 200 --lanes 2 --density 0.25 --bus-fraction 0.5 --alpha 0.05 \
    --transient 40 --steps 120 --seed 3 -o run.csv --fcd ca.fcd.xml --timeseries run_ts.csv ||
    fail "busca run --fcd failed"
}

case $case_name in
help)
  "$B" fcd --help >h.txt 2>&1 || fail "busca fcd --help exited non-zero"
  grep -q "^usage: busca fcd FILE" h.txt || fail "busca fcd --help prints no usage"
  grep -q -- "--from" h.txt || fail "busca fcd --help lacks --from"
  grep -q -- "--from S .*CA step" h.txt || fail "busca fcd --help: --from is not in CA steps"
  grep -q -- "--from-time T" h.txt || fail "busca fcd --help lacks --from-time"
  "$B" fcd -h | grep -q "usage" || fail "busca fcd -h"
  "$B" --help | grep -q "fcd" || fail "busca --help does not list fcd"
  echo "ok: busca fcd --help"
  ;;
roundtrip)
  # speeds are written with 2 decimals (m/s): each record is off by at most
  # 0.005 m/s = 0.0015 cells/step, so flow by 0.0015 x density and a lane's
  # flow by 0.0015 x n / L (n = 100 vehicles, L = 200 cells). The run's
  # window (--transient 40 --steps 120) is the FCD's CA steps 41..160.
  ca_run
  "$B" fcd ca.fcd.xml --cells 200 --lanes 2 --from 41 -o fcd.csv --timeseries ts.csv \
    --spacetime st.png --model ca || fail "busca fcd failed"
  [ "$(wc -l <fcd.csv)" -eq 2 ] || fail "fcd.csv: expected header + 1 row"
  [ "$(column fcd.csv timesteps 1)" = 120 ] || fail "timesteps $(column fcd.csv timesteps 1)"
  [ "$(column fcd.csv steps 1)" = 120 ] || fail "steps $(column fcd.csv steps 1)"
  [ "$(column fcd.csv model 1)" = ca ] || fail "model $(column fcd.csv model 1)"
  [ "$(column fcd.csv from 1)" = 41 ] && [ -z "$(column fcd.csv to 1)" ] || fail "from/to"
  [ "$(column fcd.csv first_time 1)" = 67.65 ] || fail "first_time $(column fcd.csv first_time 1)"
  [ "$(column fcd.csv dt 1)" = 1.65 ] || fail "dt $(column fcd.csv dt 1)"
  # exact: counts and loads; missing: what an FCD cannot know
  for c in vehicles buses density load_bus lane_changes; do
    [ "$(column fcd.csv $c 1)" = "$(column run.csv $c 1)" ] ||
      fail "$c: fcd $(column fcd.csv $c 1) run $(column run.csv $c 1)"
  done
  near flow "$(column fcd.csv flow 1)" "$(column run.csv flow 1)" 0.000375000001
  near flow_lane1 "$(column fcd.csv flow_lane1 1)" "$(column run.csv flow_lane1 1)" 0.00075000001
  near flow_lane2 "$(column fcd.csv flow_lane2 1)" "$(column run.csv flow_lane2 1)" 0.00075000001
  for c in speed speed_bus speed_car; do
    near $c "$(column fcd.csv $c 1)" "$(column run.csv $c 1)" 0.0015000001
  done
  for c in boarded wait_mean spawned still_waiting full_buses t_cap bus_headways; do
    [ -z "$(column fcd.csv $c 1)" ] || fail "$c is not empty: $(column fcd.csv $c 1)"
  done
  [ -z "$(column fcd.csv flow_lane3 1)" ] || fail "flow_lane3 of a 2-lane ring is not empty"
  # the observable columns are those of the result table, in its order
  obs=$(head -1 run.csv | sed 's/.*,seed,//')
  [ "$(head -1 fcd.csv | sed 's/.*,records,//')" = "$obs" ] || fail "fcd columns differ from the table"
  # time series: the columns of busca run --timeseries, one row per CA step
  [ "$(head -1 ts.csv)" = "$(head -1 run_ts.csv)" ] || fail "time series headers differ"
  [ "$(head -1 ts.csv)" = "model,step,time,$obs" ] || fail "time series header: $(head -1 ts.csv)"
  [ "$(wc -l <ts.csv)" -eq 121 ] || fail "ts.csv: expected header + 120 rows"
  [ "$(wc -l <run_ts.csv)" -eq 161 ] || fail "run_ts.csv: expected header + 160 rows"
  [ "$(column ts.csv time 1)" = 67.65 ] || fail "time series starts at $(column ts.csv time 1)"
  [ "$(column ts.csv step 1)" = 41 ] || fail "time series starts at step $(column ts.csv step 1)"
  # row k of the FCD's series is step 40 + k of the run's: the same counts,
  # speeds to the FCD's rounding (one step: 0.0015 cells/step per record)
  python3 - ts.csv run_ts.csv <<'PY' || fail "time series rows"
import csv, sys
fcd = list(csv.DictReader(open(sys.argv[1])))
run = {r["step"]: r for r in csv.DictReader(open(sys.argv[2]))}
for f in fcd:
    r = run[f["step"]]
    assert f["model"] == "ca" and r["model"] == "ca", (f["model"], r["model"])
    assert f["time"] == r["time"], (f["time"], r["time"])
    for c in ("vehicles", "buses", "density", "load_bus", "lane_changes"):
        assert f[c] == r[c], (f["step"], c, f[c], r[c])
    for c in ("flow", "speed"):
        assert abs(float(f[c]) - float(r[c])) <= 0.0015 + 1e-12, (f["step"], c, f[c], r[c])
    assert f["boarded"] == "" and r["boarded"] != "", (f["boarded"], r["boarded"])
PY
  head -c 8 st.png | od -An -c | grep -q "P   N   G" || fail "st.png is not a PNG"
  # the same from standard input, and the whole file includes timestep 0
  "$B" fcd - --cells 200 --lanes 2 --from 41 --model ca <ca.fcd.xml >stdin.csv ||
    fail "fcd from stdin"
  [ "$(column stdin.csv flow 1)" = "$(column fcd.csv flow 1)" ] || fail "stdin flow differs"
  [ "$(column stdin.csv file 1)" = "-" ] || fail "stdin file column"
  "$B" fcd ca.fcd.xml --cells 200 --lanes 2 >all.csv || fail "fcd whole file"
  [ "$(column all.csv timesteps 1)" = 160 ] || fail "whole file: $(column all.csv timesteps 1) timesteps"
  [ "$(column all.csv model 1)" = fcd ] || fail "default model $(column all.csv model 1)"
  "$B" fcd ca.fcd.xml --cells 200 --lanes 2 --from 0 >all0.csv || fail "fcd --from 0"
  [ "$(column all0.csv timesteps 1)" = 161 ] || fail "--from 0: $(column all0.csv timesteps 1) timesteps"
  # --to: inclusive; the seconds window narrows the steps
  "$B" fcd ca.fcd.xml --cells 200 --lanes 2 --from 41 --to 50 >ten.csv || fail "--to"
  [ "$(column ten.csv steps 1)" = 10 ] && [ "$(column ten.csv last_time 1)" = 82.5 ] ||
    fail "--from 41 --to 50: $(column ten.csv steps 1) steps to $(column ten.csv last_time 1)"
  "$B" fcd ca.fcd.xml --cells 200 --lanes 2 --from-time 66 --to-time 82.5 >secs.csv ||
    fail "--from-time"
  [ "$(column secs.csv flow 1)" = "$(column ten.csv flow 1)" ] || fail "--from-time/--to-time"
  echo "ok: busca fcd of busca run --fcd gives the run's flow and speeds"
  ;;
bad_values)
  ca_run
  F=ca.fcd.xml
  expect_error "no FCD file" "$B" fcd --cells 200 --lanes 2
  expect_error "give --cells L" "$B" fcd $F --lanes 2
  expect_error "give --lanes N" "$B" fcd $F --cells 200
  expect_error "'x' for --cells" "$B" fcd $F --cells x --lanes 2
  expect_error "'5' for --lanes: allowed is an integer in [1, 4]" "$B" fcd $F --cells 200 --lanes 5
  expect_error "bad --edges 300: allowed is 3..200" "$B" fcd $F --cells 200 --lanes 2 --edges 300
  expect_error "bad value 'soon' for --from: allowed is an integer" "$B" fcd $F --cells 200 \
    --lanes 2 --from soon
  expect_error "bad value '66.5' for --from" "$B" fcd $F --cells 200 --lanes 2 --from 66.5
  expect_error "bad value 'inf' for --to" "$B" fcd $F --cells 200 --lanes 2 --to inf
  expect_error "bad step window: --to 1 is before --from 5" "$B" fcd $F --cells 200 --lanes 2 \
    --from 5 --to 1
  expect_error "bad --from-time 'soon'" "$B" fcd $F --cells 200 --lanes 2 --from-time soon
  expect_error "--to-time 1 is not after --from-time 5" "$B" fcd $F --cells 200 --lanes 2 \
    --from-time 5 --to-time 1
  expect_error "bad --model 'a,b'" "$B" fcd $F --cells 200 --lanes 2 --model a,b
  expect_error "unknown option '--bogus'" "$B" fcd $F --cells 200 --lanes 2 --bogus
  expect_error "needs a value" "$B" fcd $F --cells 200 --lanes
  expect_error "more than one FCD file" "$B" fcd $F $F --cells 200 --lanes 2
  expect_error "more than one output on standard output" "$B" fcd $F --cells 200 --lanes 2 \
    --timeseries -
  expect_error "cannot open 'missing.xml'" "$B" fcd missing.xml --cells 200 --lanes 2
  expect_error "no timestep in the window" "$B" fcd $F --cells 200 --lanes 2 --from 1000
  # the wrong ring: lane ids, positions, x,y
  expect_error "and 1 lane (index 0..0)" "$B" fcd $F --cells 200 --lanes 1
  expect_error "on a ring of 200 cells, 2 lanes, 10 edges" "$B" fcd $F --cells 200 --lanes 2 \
    --edges 10
  expect_error "0.88 m from lane" "$B" fcd $F --cells 201 --lanes 2
  "$B" fcd $F --cells 201 --lanes 2 --no-geometry-check >/dev/null ||
    fail "--no-geometry-check does not skip the x,y check"
  expect_error "regression.xml:6: root element <busca-scenario> is not <fcd-export>" "$B" fcd \
    "$SRC/tests/data/cli/regression.xml" --cells 200 --lanes 2
  ;;
truncated)
  # a cut file: an error with the file and a line, and no output file at all
  ca_run
  head -c 300000 ca.fcd.xml >cut.xml
  expect_error "cut.xml:" "$B" fcd cut.xml --cells 200 --lanes 2 -o out.csv --timeseries ts.csv \
    --spacetime st.png
  grep -Eq "cut\.xml:[0-9]+: malformed XML" err.txt || fail "no line number: $(cat err.txt)"
  line=$(sed 's/.*cut\.xml:\([0-9]*\):.*/\1/' err.txt)
  total=$(wc -l <cut.xml)
  [ "$line" -ge "$total" ] && [ "$line" -le $((total + 1)) ] ||
    fail "error at line $line, the file has $total lines"
  for f in out.csv ts.csv st.png; do [ ! -e $f ] || fail "$f written after an error"; done
  [ -z "$(ls | grep tmp)" ] || fail "temporary files left: $(ls)"
  # an earlier output is left as it was
  echo keep >out.csv
  expect_error "cut.xml:" "$B" fcd cut.xml --cells 200 --lanes 2 -o out.csv
  [ "$(cat out.csv)" = keep ] || fail "out.csv changed by a failed run"
  # a bad record in the middle of a valid file: its line
  awk 'NR == 1000 { sub(/lane="e[0-9]*_/, "lane=\"x_") } { print }' ca.fcd.xml >bad.xml
  expect_error "bad.xml:1000: vehicle '" "$B" fcd bad.xml --cells 200 --lanes 2
  ;;
schema)
  # the CA's FCD against SUMO's own schema (xmllint from libxml2-utils)
  command -v xmllint >/dev/null 2>&1 || { echo "skip: no xmllint"; exit 77; }
  XSD=/usr/share/sumo/data/xsd/fcd_file.xsd
  [ -r $XSD ] || { echo "skip: no $XSD"; exit 77; }
  "$B" run --cells 100 --lanes 2 --density 0.3 --bus-fraction 0.5 --transient 5 --steps 20 \
    --fcd ca.fcd.xml -o run.csv || fail "busca run --fcd"
  # buses carry personNumber, which SUMO 1.15's schema lacks: the file
  # validates against SUMO's schema plus that one optional attribute, and
  # without the attribute against SUMO's schema as it is
  grep -q '<vehicle id="bus[0-9]*" .* personNumber="[0-9]*"/>' ca.fcd.xml || fail "no bus load"
  grep -q '<vehicle id="car[0-9]*" .*personNumber' ca.fcd.xml && fail "a car has a load"
  sed -e "s|schemaLocation=\"baseTypes.xsd\"|schemaLocation=\"$(dirname $XSD)/baseTypes.xsd\"|" \
    -e 's|\(<xsd:attribute name="slope".*/>\)|\1<xsd:attribute name="personNumber" use="optional" type="xsd:nonNegativeInteger"/>|' \
    $XSD >loads.xsd
  grep -q personNumber loads.xsd || fail "could not extend $XSD"
  xmllint --noout --nonet --schema loads.xsd ca.fcd.xml 2>err.txt || fail "invalid: $(head -3 err.txt)"
  grep -q "validates" err.txt || fail "xmllint: $(cat err.txt)"
  sed 's/ personNumber="[0-9]*"//' ca.fcd.xml >stripped.xml
  xmllint --noout --nonet --schema $XSD stripped.xml 2>err.txt || fail "invalid: $(head -3 err.txt)"
  # a window of steps
  "$B" run --cells 100 --transient 5 --steps 20 --from 10 --to 12 --fcd w.xml -o w.csv ||
    fail "busca run --fcd --from --to"
  xmllint --noout --nonet --schema loads.xsd w.xml 2>/dev/null || fail "window file invalid"
  [ "$(grep -c '<timestep' w.xml)" -eq 3 ] || fail "steps 10..12 are 3 timesteps"
  grep -q '<timestep time="16.50">' w.xml || fail "step 10 is at 16.50 s"
  echo "ok: busca run --fcd validates against $XSD (plus personNumber)"
  ;;
loads)
  # one bus, one passenger ahead: personNumber is 0 until it boards, then 1;
  # busca fcd reports the mean load of the bus records
  printf 'kind,lane,cell,speed\nbus,1,0,0\npassenger,,10,\n' >state.csv
  "$B" run --cells 100 --alpha 0 --transient 0 --steps 30 --state state.csv --fcd f.xml \
    -o run.csv || fail "busca run --state --fcd"
  [ "$(column run.csv boarded 1)" = 1 ] || fail "the passenger did not board"
  loads=$(grep -o 'personNumber="[0-9]*"' f.xml | tr -dc '01\n' | uniq | tr '\n' ' ')
  [ "$loads" = "0 1 " ] || fail "loads over time: '$loads', want '0 1 '"
  ones=$(grep -c 'personNumber="1"' f.xml)
  "$B" fcd f.xml --cells 100 --lanes 1 -o fcd.csv --timeseries ts.csv || fail "busca fcd"
  # steps 1..30 (timestep 0 is no step): the CA's own load_bus, exactly
  near load_bus "$(column fcd.csv load_bus 1)" "$(awk -v n=$ones 'BEGIN { printf "%.15g", n / 30 }')" 1e-9
  [ "$(column fcd.csv load_bus 1)" = "$(column run.csv load_bus 1)" ] ||
    fail "load_bus: fcd $(column fcd.csv load_bus 1), run $(column run.csv load_bus 1)"
  [ "$(column ts.csv load_bus 1)" = 0 ] && [ "$(column ts.csv load_bus 30)" = 1 ] ||
    fail "time series load_bus"
  "$B" run --cells 100 --bus-fraction 0 --transient 0 --steps 5 --fcd cars.xml -o r2.csv ||
    fail "cars only"
  "$B" fcd cars.xml --cells 100 --lanes 1 -o c.csv || fail "busca fcd of cars"
  [ -z "$(column c.csv load_bus 1)" ] || fail "load_bus without buses is not empty"
  sed 's/personNumber="1"/personNumber="-1"/' f.xml >bad.xml
  expect_error "personNumber=\"-1\": allowed is a whole number >= 0" \
    "$B" fcd bad.xml --cells 100 --lanes 1
  echo "ok: bus loads in the CA's FCD, read back by busca fcd"
  ;;
*)
  echo "unknown case '$case_name'" >&2
  exit 2
  ;;
esac
exit 0
