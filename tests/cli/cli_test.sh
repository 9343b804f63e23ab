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
no_args)
  # busca alone prints the help on stdout and exits 0 (it runs nothing)
  "$B" >h.txt 2>e.txt || fail "busca with no arguments exited $?"
  grep -q "^commands:" h.txt || fail "busca alone prints no help"
  [ ! -s e.txt ] || fail "busca alone wrote to stderr: $(cat e.txt)"
  "$B" --help >h2.txt && cmp -s h.txt h2.txt || fail "busca alone differs from busca --help"
  grep -q "Exit status" h.txt || fail "busca --help states no exit status"
  echo "ok: busca alone prints its help, exit 0"
  ;;
default_run)
  # stdout not a terminal: the CSV, as before
  "$B" run >d.csv || fail "busca run failed"
  [ "$(wc -l <d.csv)" -eq 2 ] || fail "default run: expected header + 1 row"
  head -1 d.csv | grep -q "^model,car_following,step_length,point,trial,cells" || fail "header"
  [ "$(column d.csv density 1)" = "0.2" ] || fail "realised density $(column d.csv density 1)"
  [ "$(column d.csv vehicles 1)" = "100" ] || fail "vehicles"
  echo "ok: default run gives one row, density 0.2, 100 vehicles"
  ;;
summary)
  # --summary (as on a terminal): observables with units and the state
  "$B" run "$SRC/scenarios/default.xml" --summary >s.txt 2>e.txt || fail "run --summary"
  [ ! -s e.txt ] || fail "stderr: $(cat e.txt)"
  grep -q "^  mean speed    0.5028 cells/step (6.034 km/h" s.txt || fail "speed line: $(cat s.txt)"
  grep -q "^  flow          0.1006 vehicles per cell per step" s.txt || fail "flow line"
  grep -q "^  state: platoon: buses travel bunched" s.txt || fail "default scenario not a platoon"
  grep -q "^CSV not written: add -o FILE" s.txt || fail "no hint where the CSV goes"
  ! grep -q "^model," s.txt || fail "CSV header in the summary"
  # with -o the CSV goes to the file and the summary says so
  "$B" run --summary --trials 3 -o r.csv >s3.txt || fail "run -o"
  [ "$(wc -l <r.csv)" -eq 4 ] || fail "r.csv rows"
  grep -q "^CSV (one row per realisation, every column): r.csv$" s3.txt || fail "CSV line"
  grep -q "mean ± standard error over realisations" s3.txt || fail "trials: no ± explained"
  grep -q "^  state: platoon (all 3 realisations)" s3.txt || fail "state of 3 trials: $(grep state s3.txt)"
  # the three readings (thresholds: busca_reading.h; the numbers: README)
  "$B" run --bus-fraction 0 --density 0.12 --summary >ff.txt || fail "free flow run"
  grep -q "^  state: free flow" ff.txt || fail "cars at rho 0.12: $(grep state ff.txt)"
  "$B" run --density 0.8 --summary >cg.txt || fail "congested run"
  grep -q "^  state: congested" cg.txt || fail "buses at rho 0.8: $(grep state cg.txt)"
  "$B" run --lanes 2 --density 0.3 --summary >l2.txt || fail "two lanes"
  grep -q "^  car speed " l2.txt && grep -q "^  lane changes " l2.txt || fail "cars/lanes lines"
  EXPECT_RC=2 expect_error "--summary and -o - both write to stdout" "$B" run --summary -o -
  # a terminal (script(1) gives one): the summary, no CSV; -o - forces the CSV
  if command -v script >/dev/null 2>&1; then
    script -qec "$B run --steps 300 --transient 300" ts1.txt >tty.txt </dev/null ||
      fail "run on a terminal"
    grep -q "state: " tty.txt || fail "no summary on a terminal: $(head -3 tty.txt)"
    ! grep -q "model,car_following" tty.txt || fail "CSV on a terminal without -o"
    script -qec "$B run --steps 300 --transient 300 -o -" ts2.txt >tty2.txt </dev/null ||
      fail "run -o - on a terminal"
    grep -q "model,car_following" tty2.txt && ! grep -q "state: " tty2.txt ||
      fail "-o - on a terminal"
    script -qec "$B run --steps 300 --transient 300 --no-summary" ts3.txt >tty3.txt </dev/null
    grep -q "model,car_following" tty3.txt || fail "--no-summary on a terminal"
    echo "ok: on a terminal: summary; -o - and --no-summary: the CSV"
  fi
  echo "ok: the summary: units, state (free flow, platoon, congested), where the CSV went"
  ;;
numbers)
  # 10^E and A/B wherever a number is; the CSV's parameters exact, measured <= 10 digits
  "$B" run --alpha 10^-1.6 --lanes 3 --steps 200 --transient 200 >n.csv || fail "10^-1.6"
  [ "$(column n.csv alpha 1)" = "0.025118864315095794" ] || fail "alpha $(column n.csv alpha 1)"
  [ "$(column n.csv bus_fraction 1)" = "0.3333333333333333" ] || fail "default f_B on 3 lanes"
  "$B" run --bus-fraction 1/3 --lanes 3 --steps 200 --transient 200 >t.csv || fail "1/3"
  cmp -s n.csv t.csv || true
  [ "$(column t.csv bus_fraction 1)" = "0.3333333333333333" ] || fail "1/3"
  "$B" run --lanes 4 --steps 100 --transient 100 >f.csv || fail "--lanes 4 with the default f_B"
  [ "$(column f.csv bus_fraction 1)" = "0.25" ] || fail "f_B on 4 lanes"
  EXPECT_RC=2 expect_error "at most 1/3" "$B" run --lanes 3 --bus-fraction 1
  EXPECT_RC=2 expect_error "bad value '1/0' for density" "$B" run --density 1/0
  "$B" plot n.csv -x alpha -y flow --font-size 24/2 -o p.svg || fail "plot --font-size 24/2"
  # measured columns (vehicles on): at most 10 significant digits; "1.6637499999999998" never
  "$B" run "$SRC/scenarios/default.xml" >d.csv || fail "default"
  [ "$(column d.csv wait_median_min 1)" = "1.66375" ] || fail "wait_median_min $(column d.csv wait_median_min 1)"
  [ "$(column d.csv wait_mean 1)" = "195.4837377" ] || fail "wait_mean $(column d.csv wait_mean 1)"
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "vehicles") first = i; next }
    { for (i = first; i <= NF; i++) { m = $i; sub(/[eE].*/, "", m); gsub(/[^0-9]/, "", m)
        sub(/^0+/, "", m); if (length(m) > 10) { print "field " i ": " $i; bad = 1 } } }
    END { exit bad }' d.csv n.csv || fail "a measured value with more than 10 digits"
  echo "ok: 10^E and A/B accepted; default f_B = 1/N; measured columns <= 10 digits"
  ;;
did_you_mean)
  # every command: the nearest option, '_' read as '-'; exit 2, one line
  EXPECT_RC=2
  expect_error "unknown option '--densty': did you mean --density?" "$B" run --densty 0.3
  expect_error "did you mean --bus-fraction?" "$B" run --bus_fraction 0.5
  expect_error "did you mean --bus-fraction?" "$B" run --bus_fraction=0.5
  expect_error "did you mean --dry-run?" "$B" sweep --dryrun "$DATA/small_sweep.xml"
  expect_error "did you mean --quiet?" "$B" merge --quite a.csv
  expect_error "did you mean --seconds?" "$B" bench --second 1
  expect_error "did you mean --edges?" "$B" net --edge 4 -o x.net.xml
  expect_error "did you mean --legend?" "$B" plot x.csv --legand top -o x.svg
  expect_error "did you mean --threshold?" "$B" analyze crossover x.csv --treshold 1
  expect_error "did you mean --timeseries?" "$B" fcd x.xml --timeseris t.csv
  expect_error "unknown option '--frobnicate' (see busca run --help)" "$B" run --frobnicate
  if "$B" sumo --help >/dev/null 2>&1; then
    expect_error "did you mean --density?" "$B" sumo --densty 0.3
    expect_error "did you mean --car-following?" "$B" sumo --car_following IDM
    expect_error "did you mean --arrivals-per-hour?" "$B" sumo -c x.sumocfg --arrivals-per-hr 5
  fi
  ;;
exit_codes)
  # one convention: 0 done, 2 a bad command line or scenario, 1 a run-time failure
  printf 'x,y\n1,2\n' >d.csv
  EXPECT_RC=2
  for cmd in run sweep merge bench net plot "analyze crossover" fcd; do
    expect_error "unknown option '--bogus'" "$B" $cmd --bogus
  done
  expect_error "bad value '2' for density" "$B" run --density 2
  expect_error "missing.xml" "$B" run missing.xml
  expect_error "missing.xml" "$B" sweep missing.xml
  expect_error "bad_scenario_value.xml" "$B" sweep "$DATA/bad_scenario_value.xml"
  expect_error "--seconds" "$B" bench --seconds 0
  expect_error "-o" "$B" net --cells 100
  expect_error "no output file" "$B" plot d.csv -x x -y y
  expect_error "missing what to do" "$B" analyze
  expect_error "no FCD file" "$B" fcd
  EXPECT_RC=1
  expect_error "no-such-dir" "$B" run --steps 10 --transient 0 -o no-such-dir/r.csv
  expect_error "no-such-dir" "$B" sweep "$DATA/small_sweep.xml" -o no-such-dir/s.csv
  expect_error "missing.csv" "$B" run --state missing.csv
  expect_error "missing.csv" "$B" plot missing.csv -x x -y y -o p.svg
  expect_error "missing.csv" "$B" analyze crossover missing.csv -x x -y y
  expect_error "missing.xml" "$B" fcd missing.xml --cells 100 --lanes 1
  unset EXPECT_RC
  for cmd in run sweep merge bench net plot analyze fcd; do
    "$B" $cmd --help >h.txt || fail "busca $cmd --help exited $?"
    grep -q "Exit status" h.txt || fail "busca $cmd --help states no exit status"
  done
  if "$B" sumo --help >h.txt 2>/dev/null; then
    grep -q "Exit status" h.txt || fail "busca sumo --help states no exit status"
    EXPECT_RC=2 expect_error "did you mean" "$B" sumo --densty 0.3
    EXPECT_RC=2 expect_error "missing.xml" "$B" sumo missing.xml
  fi
  echo "ok: exit codes 2 (usage) and 1 (run time) in every command, in every --help"
  ;;
degenerate)
  # no vehicles: refused; a stop spacing that does not divide L: warned
  EXPECT_RC=2 expect_error "density 0.001 on 500 cells x 1 lane gives 0 vehicles: allowed is a density >= 1/(L N) = 0.002" \
    "$B" run --density 0.001
  "$B" run --stop-spacing 7 --steps 100 --transient 100 >s.csv 2>e.txt || fail "stop spacing 7"
  [ "$(wc -l <e.txt)" -eq 1 ] && grep -q "warning: stop_spacing 7 does not divide cells 500: 72 stops, the last gap 3 cells" e.txt ||
    fail "no warning: $(cat e.txt)"
  [ "$(wc -l <s.csv)" -eq 2 ] || fail "the warned run wrote no row"
  "$B" run --stop-spacing 5 --steps 100 --transient 100 >s.csv 2>e.txt && [ ! -s e.txt ] ||
    fail "d = 5 divides 500: $(cat e.txt)"
  # a sweep step that misses 'to' is refused, naming the values
  cat >off.xml <<'XML'
<busca-scenario trials="1">
  <param key="steps" value="10"/>
  <sweep key="density" from="0.1" to="0.5" step="0.15"/>
</busca-scenario>
XML
  EXPECT_RC=2 expect_error "off.xml:3: sweep 'density' from 0.1 to 0.5 step 0.15 does not land on 0.5 (it gives 0.1, 0.25, 0.4)" \
    "$B" sweep off.xml --dry-run
  cat >zero.xml <<'XML'
<busca-scenario trials="1">
  <sweep key="density" values="0.001 0.1"/>
</busca-scenario>
XML
  EXPECT_RC=2 expect_error "point 0 (density=0.001): density 0.001 on 500 cells" "$B" sweep zero.xml
  # --dry-run lists every axis's values and the warnings
  cat >ok.xml <<'XML'
<busca-scenario trials="2">
  <sweep key="stop_spacing" values="5 7"/>
  <sweep key="density" from="0.1" to="0.4" step="0.15"/>
  <sweep key="alpha" log10-from="-3" log10-to="-2" count="3"/>
</busca-scenario>
XML
  "$B" sweep ok.xml --dry-run >dry.txt 2>dry.err || fail "dry run"
  grep -q "^stop_spacing: 2 values: 5 7$" dry.txt || fail "stop_spacing values: $(cat dry.txt)"
  grep -q "^density: 3 values: 0.1 0.25 0.4$" dry.txt || fail "density values"
  grep -q "^alpha: 3 values: 0.001 0.00316227766017 0.01$" dry.txt || fail "alpha values: $(grep alpha dry.txt)"
  [ "$(grep -c "warning: point .*stop_spacing=7" dry.txt)" -eq 9 ] || fail "warnings in the dry run"
  if "$B" sumo --help >/dev/null 2>&1; then
    EXPECT_RC=2 expect_error "gives 0 vehicles" "$B" sumo --density 0.001
    "$B" sumo ok.xml --dry-run >sdry.txt 2>se.txt || fail "busca sumo --dry-run"
    grep -q "^density: 3 values: 0.1 0.25 0.4$" sdry.txt || fail "sumo dry run values: $(cat sdry.txt)"
    grep -q "warning: ok.xml: point 9 (stop_spacing=7, density=0.1, alpha=0.001)" se.txt ||
      fail "sumo warning: $(cat se.txt)"
  fi
  echo "ok: no vehicles refused, stop spacing warned, off-grid sweeps refused, dry run lists values"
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
  grep -Eq "2 lanes, L=500.*parallel .* lanes(512)? " b.txt || fail "2-lane parallel row: $(cat b.txt)"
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
  "$B" run $R --spacetime st.svg --spacetime-bin mean -o run.csv || fail "svg"
  "$B" run $R --spacetime st.pdf --spacetime-scale 2x3 -o run.csv || fail "pdf"
  "$B" run $R --spacetime st.png -o run.csv || fail "png"
  "$B" run $R --spacetime raw.png --spacetime-scale raw -o run.csv || fail "raw"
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
