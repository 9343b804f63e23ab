#!/bin/sh
# cli_test.sh CASE BUSCA SOURCE_DIR - the busca command as a user runs it.
# Each case prints what it checks and exits non-zero on the first failure.
set -u
case_name=$1
B=$2
SRC=$3
DATA=$SRC/tests/data/cli
. "$SRC/tests/cli/lib.sh"

case $case_name in
help)
  for cmd in run sweep bench net; do
    "$B" $cmd --help >h.txt 2>&1 || fail "busca $cmd --help exited non-zero"
    grep -q "usage" h.txt || fail "busca $cmd --help prints no usage"
  done
  "$B" --help | grep -q "commands:" || fail "busca --help lists no commands"
  expect_error "unknown command 'frobnicate'" "$B" frobnicate
  ;;
default_run)
  "$B" >d.csv || fail "busca with no arguments failed"
  [ "$(wc -l <d.csv)" -eq 2 ] || fail "default run: expected header + 1 row"
  head -1 d.csv | grep -q "^model,car_following,step_length,point,trial,cells" || fail "header"
  [ "$(column d.csv density 1)" = "0.2" ] || fail "realised density $(column d.csv density 1)"
  [ "$(column d.csv vehicles 1)" = "100" ] || fail "vehicles"
  echo "ok: default run gives one row, density 0.2, 100 vehicles"
  ;;
scenario_run)
  "$B" run "$SRC/scenarios/default.xml" --steps 200 >s.csv || fail "run default.xml"
  [ "$(column s.csv cells 1)" = "500" ] || fail "cells from the scenario"
  [ "$(column s.csv steps 1)" = "200" ] || fail "flags override the scenario"
  expect_error "busca sweep" "$B" run "$DATA/small_sweep.xml"
  ;;
bad_values)
  expect_error "(0, 1]" "$B" run --density 0
  expect_error "'1.5'" "$B" run --density 1.5
  expect_error "1/2" "$B" run --lanes 2 --bus-fraction 0.6
  expect_error "alpha" "$B" run --alpha -0.1
  expect_error "stop_spacing" "$B" run --stop-spacing 0
  expect_error "dwell" "$B" run --dwell 0
  expect_error "lanes" "$B" run --lanes 5
  expect_error "unknown option '--bogus'" "$B" run --bogus 1
  expect_error "needs a value" "$B" run --cells
  expect_error "parallel or sequential" "$B" run --update random
  expect_error "ignore or brake" "$B" run --full-bus stop
  expect_error "yes, no or only" "$B" bench --lockstep maybe
  expect_error "both alpha" "$B" run --alpha 0.1 --arrivals 2
  expect_error "arrivals" "$B" run --cells 100 --arrivals 200
  expect_error "--seconds" "$B" bench --seconds 0
  expect_error "-o" "$B" net --cells 100
  ;;
full_bus)
  # a full bus brakes for passengers it cannot take: other rows, same vehicles
  set -- --cells 300 --density 0.1 --capacity 3 --alpha 0.05 --transient 100 --steps 400
  "$B" run "$@" --full-bus ignore >ignore.csv || fail "run --full-bus ignore"
  "$B" run "$@" --full-bus brake >brake.csv || fail "run --full-bus brake"
  [ "$(column ignore.csv full_bus 1)" = "ignore" ] || fail "full_bus column (ignore)"
  [ "$(column brake.csv full_bus 1)" = "brake" ] || fail "full_bus column (brake)"
  [ "$(column brake.csv full_buses 1)" = "$(column brake.csv buses 1)" ] || fail "buses fill up"
  [ "$(column ignore.csv speed_bus 1)" != "$(column brake.csv speed_bus 1)" ] ||
    fail "brake changed nothing"
  "$B" run "$@" >default.csv || fail "run"
  same_table default.csv ignore.csv
  echo "ok: full_bus brake gives other rows than ignore, the default"
  ;;
bench_cases)
  # figures are not checked (speed is never a test): the cases run, no allocations
  "$B" bench --case 3 --cells 500 --seconds 0.03 --lockstep no >b.txt || fail "bench 2 lanes"
  grep -q "2 lanes, L=500.*parallel .* lanes " b.txt || fail "2-lane parallel row: $(cat b.txt)"
  grep -q "2 lanes, L=500.*sequential" b.txt || fail "2-lane sequential row"
  "$B" bench --case 1 --cells 500 --seconds 0.03 --lockstep only --trials 16 >l.txt ||
    fail "bench lockstep"
  grep -q " 16 scalar " l.txt || fail "lockstep scalar row: $(cat l.txt)"
  awk 'FNR > 2 && $NF != 0 { bad = 1 } END { exit bad }' b.txt l.txt ||
    fail "allocations in the step loop"
  echo "ok: bench cases run without allocating"
  ;;
bad_files)
  expect_error "bad_scenario.xml:" "$B" run "$DATA/bad_scenario.xml"
  expect_error "1.7" "$B" run "$DATA/bad_scenario_value.xml"
  expect_error "bad_state_two.csv:3: two vehicles in lane 1 cell 10" \
    "$B" run --state "$DATA/bad_state_two.csv"
  expect_error "bad_state_bus_lane.csv:3: bus in lane 2" \
    "$B" run --lanes 2 --bus-fraction 0.5 --state "$DATA/bad_state_bus_lane.csv"
  expect_error "bad_state_kind.csv:3" "$B" run --state "$DATA/bad_state_kind.csv"
  expect_error "missing.csv" "$B" run --state missing.csv
  expect_error "missing.xml" "$B" sweep missing.xml
  ;;
no_partial_output)
  echo keep >out.csv
  expect_error "no-such-dir" "$B" run -o out.csv --trajectory no-such-dir/t.csv
  [ "$(cat out.csv)" = keep ] || fail "a failed run replaced out.csv"
  expect_error "two vehicles" "$B" run -o new.csv --trajectory t.csv \
    --state "$DATA/bad_state_two.csv"
  [ ! -e new.csv ] || fail "a failed run left new.csv"
  [ ! -e t.csv ] || fail "a failed run left t.csv"
  leftovers=$(ls -A | grep -v -e '^out.csv$' -e '^out.txt$' -e '^err.txt$' || true)
  [ -z "$leftovers" ] || fail "temporary files left: $leftovers"
  echo "ok: failed runs leave no output and keep existing files"
  ;;
determinism)
  for u in parallel sequential; do
    "$B" run --lanes 2 --bus-fraction 0.5 --update $u --seed 5 --steps 500 --transient 100 \
      --trials 3 -o a.csv || fail "run a"
    "$B" run --lanes 2 --bus-fraction 0.5 --update $u --seed 5 --steps 500 --transient 100 \
      --trials 3 -o b.csv || fail "run b"
    "$B" run --lanes 2 --bus-fraction 0.5 --update $u --seed 6 --steps 500 --transient 100 \
      --trials 3 -o c.csv || fail "run c"
    cmp -s a.csv b.csv || fail "same seed, different CSV ($u)"
    if cmp -s a.csv c.csv; then fail "different seeds, same CSV ($u)"; fi
    echo "ok: $u update: same seed same CSV, other seed other CSV"
  done
  ;;
state_run)
  "$B" run --state "$DATA/state_one_bus.csv" --transient 0 --steps 20 --p-slow 0 --alpha 0 \
    -o s.csv --trajectory t.csv || fail "state run"
  [ "$(column s.csv vehicles 1)" = 1 ] || fail "one vehicle"
  [ "$(column s.csv boarded 1)" = 1 ] || fail "the passenger boards"
  # accelerates 1, then p = 3: brake early to 2, then 1 beside, boards
  awk -F, 'NR > 1 && $1 <= 4 { printf "%s:%s ", $5, $6 } END { print "" }' t.csv >seq.txt
  grep -q "^10:0 11:1 13:2 14:1 14:0 $" seq.txt || fail "bus path $(cat seq.txt)"
  echo "ok: explicit state: the bus brakes for and boards the passenger"
  ;;
outputs)
  "$B" run --lanes 2 --bus-fraction 0.5 --density 0.3 --alpha 0.1 --transient 0 --steps 50 \
    --trajectory t.csv --timeseries ts.csv --spacetime st.png --fcd f.xml -o r.csv || fail run
  [ "$(wc -l <t.csv)" -eq $((51 * 300 + 1)) ] || fail "trajectory rows $(wc -l <t.csv)"
  [ "$(wc -l <ts.csv)" -eq 51 ] || fail "time series rows $(wc -l <ts.csv)"
  [ "$(od -An -tx1 -N8 st.png | tr -d ' ')" = 89504e470d0a1a0a ] || fail "PNG signature"
  grep -q "<fcd-export" f.xml && tail -1 f.xml | grep -q "</fcd-export>" || fail "FCD document"
  [ "$(grep -c "<timestep" f.xml)" -eq 51 ] || fail "FCD timesteps"
  echo "ok: trajectories, time series, PNG and FCD written whole"
  ;;
spacetime)
  # the figure in three formats from the extension; the exact raw image; the
  # bin size; bad values are one-line usage errors that write nothing
  R="--lanes 2 --bus-fraction 0.5 --density 0.3 --alpha 0.1 --capacity 5 --transient 0 --steps 60"
  "$B" run $R --spacetime st.svg --spacetime-bin mean -o /dev/null || fail "svg"
  "$B" run $R --spacetime st.pdf --spacetime-scale 2x3 -o /dev/null || fail "pdf"
  "$B" run $R --spacetime st.png -o /dev/null || fail "png"
  "$B" run $R --spacetime raw.png --spacetime-scale raw -o /dev/null || fail "raw"
  is_figure svg st.svg
  is_figure pdf st.pdf
  is_figure png st.png
  is_figure png raw.png
  # raw: 2 x 500 cells + a 4-pixel gap wide, steps 0..60 tall
  [ "$(png_size raw.png)" = "1004 61" ] || fail "raw.png is not 1004 x 61: $(png_size raw.png)"
  grep -q '^<title>CA: L = 500, N = 2, ρ = 0.3, f_B = 0.5, α = 0.1, c = 5</title>$' st.svg ||
    fail "title: $(grep '<title>' st.svg)"
  grep -q '^key: full bus$' st.svg || fail "no full bus in the key (capacity 5)"
  grep -q '^bins: 1 cell × 1 step = 1 × 8 pixels$' st.svg || fail "bins: $(grep bins: st.svg)"
  EXPECT_RC=2
  expect_error "bad value '0x2' for --spacetime-scale: allowed are auto, raw, C or CxS" \
    "$B" run $R --spacetime e.png --spacetime-scale 0x2
  expect_error "bad value 'max' for --spacetime-bin: allowed are auto, priority, mean" \
    "$B" run $R --spacetime e.png --spacetime-bin max
  expect_error "cannot tell the format of --spacetime 'e.jpg': allowed extensions are .png, .svg, .pdf" \
    "$B" run $R --spacetime e.jpg
  expect_error "--spacetime-scale raw writes a PNG: 'e.svg' is not a .png" \
    "$B" run $R --spacetime e.svg --spacetime-scale raw
  [ ! -e e.png ] && [ ! -e e.svg ] || fail "a failed run left a diagram"
  "$B" run --help | grep -q -- "--spacetime-scale" || fail "--help lacks --spacetime-scale"
  echo "ok: space-time figures (SVG, PDF, PNG), raw exact PNG, bins, errors"
  ;;
sweep_threads)
  "$B" sweep "$DATA/small_sweep.xml" --threads 1 -o s1.csv || fail "sweep 1 thread"
  "$B" sweep "$DATA/small_sweep.xml" --threads 2 -o s2.csv || fail "sweep 2 threads"
  cmp -s s1.csv s2.csv || fail "1 thread and 2 threads differ"
  [ "$(wc -l <s1.csv)" -eq 13 ] || fail "expected 12 rows"
  [ ! -e s1.csv.partial ] || fail ".partial left"
  # a sweep row is reproduced by busca run with the same parameters and seed
  "$B" run --cells 200 --transient 200 --steps 300 --density 0.3 --alpha 0.1 --seed 7 \
    --trials 2 -o r.csv || fail "run"
  want=$(awk -F, 'NR == 3 { $4 = ""; print }' OFS=, r.csv)
  got=$(awk -F, -v d=0.3 -v a=0.1 'NR > 1 && $11 == d && $13 == a && $5 == 1 { $4 = ""; print }' \
    OFS=, s1.csv)
  [ -n "$got" ] && [ "$want" = "$got" ] || fail "sweep row differs from busca run: $got / $want"
  echo "ok: sweep identical on 1 and 2 threads; rows reproducible with busca run"
  ;;
lockstep)
  # trials in SIMD lockstep (blocks of 16) give the rows of trials run one by one
  set -- --cells 300 --density 0.25 --alpha 0.05 --transient 100 --steps 300 --trials 35
  "$B" run "$@" --lockstep no -o no.csv || fail "run --lockstep no"
  "$B" run "$@" -o yes.csv || fail "run (lockstep)"
  cmp -s no.csv yes.csv || fail "busca run: lockstep rows differ from one by one"
  "$B" run "$@" --trajectory t.csv -o obs.csv || fail "run with trial 0 observed"
  cmp -s no.csv obs.csv || fail "busca run: rows differ when trial 0 is observed"
  expect_error "yes or no" "$B" run --lockstep maybe
  cat >grid.xml <<EOF
<busca-scenario name="lockstep" seed="3" trials="20">
  <param key="cells" value="200"/>
  <param key="transient" value="50"/>
  <param key="steps" value="200"/>
  <param key="bus_fraction" value="0.5"/>
  <sweep key="density" values="0.1 0.4"/>
  <sweep key="lanes" values="1 2"/>
</busca-scenario>
EOF
  "$B" sweep grid.xml --threads 1 --lockstep no -q -o s0.csv || fail "sweep --lockstep no"
  for j in 1 2 3; do
    "$B" sweep grid.xml --threads $j -q -o s$j.csv || fail "sweep $j threads"
    cmp -s s0.csv s$j.csv || fail "sweep on $j threads in lockstep differs from one by one"
  done
  expect_error "yes or no" "$B" sweep grid.xml --lockstep maybe
  echo "ok: lockstep rows equal one-by-one rows (run and sweep, 1-3 threads)"
  ;;
regression)
  "$B" run "$DATA/regression.xml" -o now.csv || fail "run"
  same_table now.csv "$DATA/regression.csv" 1e-9
  echo "ok: matches tests/data/cli/regression.csv"
  ;;
*)
  fail "no such case: $case_name"
  ;;
esac
exit 0
