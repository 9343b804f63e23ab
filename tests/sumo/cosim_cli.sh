#!/bin/sh
# cosim_cli.sh BUSCA CASE WORKDIR DATADIR - `busca sumo` command-line cases.
# Each case checks exit codes, one-line error messages and output files.
set -u
B=$1 CASE=$2 W=$3 D=$4
. "$(dirname "$0")/sumo_cli_lib.sh"

case $CASE in
help)
  "$B" sumo --help >"$W/help" || fail "--help exit status"
  for w in --car-following --step-length --sigma --state --fcd --spacetime --gui --keep-files \
    --density --trials --pickup --net-cache --no-cache --timeseries; do
    grep -q -- "$w" "$W/help" || fail "--help does not mention $w"
  done
  ;;
bad_values)
  expect_error 2 "bad value '0' for step_length: allowed is 1.65 s divided" --step-length 0
  expect_error 2 "bad value '1.0' for step_length" --step-length 1.0
  expect_error 2 "unknown car-following model 'Foo'" --car-following Foo
  expect_error 2 "allowed is a number in \[0, 1\]" --sigma 2
  expect_error 2 "bad value 'x' for sigma: allowed is a number in" --sigma x
  # CA-only settings are refused, naming what SUMO uses instead (issue 6)
  expect_error 2 "busca sumo: --p-slow 0.3 applies to the CA only; SUMO's randomness is --sigma" --p-slow 0.3
  expect_error 2 "--update sequential applies to the CA only" --update sequential
  expect_error 2 "--p-lane 0.5 applies to the CA only; SUMO takes p_lane 0" --lanes 2 --bus-fraction 0.5 --p-lane 0.5
  expect_error 2 "model ca is the cellular automaton" --model ca
  expect_error 2 "bad value 'Foo' for model" --model Foo
  expect_error 2 "unknown option '--nope'" --nope
  expect_error 2 "density" --density 2
  expect_error 2 "unknown <sumo> attribute 'car_follow'" "$D/bad_sumo_attr.xml"
  expect_error 1 "no_such_state.csv" --state "$W/no_such_state.csv"
  # W99 collides at SUMO steps of 1.65 s: the error says that a shorter step avoids it
  W99="--cells 300 --density 0.2 --alpha 0.05 --transient 300 --steps 300 --car-following W99"
  expect_error 1 "collided at t=6.60 s: W99 collides at --step-length 1.65; a shorter step avoids it (0.825 or less" $W99
  "$B" sumo $W99 --step-length 0.825 -o "$W/w99.csv" 2>"$W/err" || fail "W99 at 0.825 s: $(cat "$W/err")"
  expect_error 1 "$W/no/dir" --cells 100 --steps 2 --transient 0 -o "$W/no/dir/out.csv"
  [ ! -e "$W/no/dir/out.csv" ] || fail "a failed run left its CSV"
  ;;
run_outputs)
  "$B" sumo --cells 200 --density 0.2 --alpha 0.05 --transient 10 --steps 40 --trials 2 \
    --step-length 0.825 -o "$W/r.csv" --fcd "$W/r.fcd.xml" --spacetime "$W/st.png" \
    --keep-files "$W/keep" 2>"$W/err" || fail "run failed: $(cat "$W/err")"
  [ "$(wc -l <"$W/r.csv")" -eq 3 ] || fail "r.csv should have a header and 2 rows"
  head -1 "$W/r.csv" | grep -q '^model,car_following,step_length,' || fail "CSV header"
  sed -n 2p "$W/r.csv" | grep -q '^sumo,Krauss,0.825,0,0,200,' || fail "row 1: $(sed -n 2p "$W/r.csv")"
  sed -n 3p "$W/r.csv" | grep -q '^sumo,Krauss,0.825,0,1,200,' || fail "row 2"
  grep -q '<fcd-export' "$W/r.fcd.xml" && grep -q '</fcd-export>' "$W/r.fcd.xml" || fail "FCD"
  [ "$(grep -c '<timestep' "$W/r.fcd.xml")" -eq 101 ] || fail "FCD timesteps (want 1 + 50 x 2)"
  ls "$W" | grep -q 'tmp' && fail "temporary files left: $(ls "$W")"
  head -c 8 "$W/st.png" | od -c | grep -q 'P   N   G' || fail "space-time PNG"
  [ -s "$W/keep/cosim.add.xml" ] && [ -s "$W/keep/ring200_1.net.xml" ] || fail "--keep-files"
  grep -q 'carFollowModel="Krauss"' "$W/keep/cosim.add.xml" || fail "vType model"
  grep -q 'trial 0' "$W/keep/ring.sumocfg" || fail "--keep-files keeps realisation 0's ring.sumocfg"
  # a state file: one bus, one passenger; the CA's columns, one boarding
  "$B" sumo --cells 200 --alpha 0 --transient 0 --steps 30 --state "$D/one_bus.csv" \
    -o "$W/s.csv" 2>"$W/err" || fail "state run failed: $(cat "$W/err")"
  python3 - "$W/s.csv" <<'PY' || fail "state run values"
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
assert row["vehicles"] == "1" and row["buses"] == "1", row
assert row["boarded"] == "1" and row["still_waiting"] == "0", row
PY
  ;;
scenario)
  "$B" sumo "$D/small.xml" -o "$W/sc.csv" 2>"$W/err" || fail "scenario run: $(cat "$W/err")"
  [ "$(wc -l <"$W/sc.csv")" -eq 3 ] || fail "two trials expected"
  sed -n 2p "$W/sc.csv" | grep -q '^sumo,IDM,0.55,0,0,200,2,' || fail "row: $(sed -n 2p "$W/sc.csv")"
  # flags override the scenario
  "$B" sumo "$D/small.xml" --trials 1 --car-following EIDM -o "$W/sc2.csv" 2>"$W/err" ||
    fail "override run: $(cat "$W/err")"
  sed -n 2p "$W/sc2.csv" | grep -q '^sumo,EIDM,0.55,' || fail "override row"
  ;;
grid)
  # a 2x2 grid x 2 trials: 8 rows, point-major, trials within a point
  "$B" sumo "$D/grid.xml" -o "$W/g.csv" 2>"$W/err" || fail "grid run: $(cat "$W/err")"
  [ ! -e "$W/g.csv.partial" ] || fail "grid left its .partial"
  python3 - "$W/g.csv" <<'PY' || fail "grid rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 8, len(rows)
points = [("0.1", "0"), ("0.1", "1"), ("0.3", "0"), ("0.3", "1")]
want = [(p, t) + points[p] for p in range(4) for t in range(2)]
got = [(int(r["point"]), int(r["trial"]), r["density_requested"], r["bus_fraction"]) for r in rows]
assert got == want, got
for r in rows:
    assert r["model"] == "sumo" and r["car_following"] == "Krauss" and r["cells"] == "150", r
    assert r["seed"] == "5" and r["trials"] == "2" and r["steps"] == "80", r
    assert r["buses"] == ("0" if r["bus_fraction"] == "0" else r["vehicles"]), r
    assert float(r["flow"]) > 0, r
PY
  # point 2's trials are the rows of a single-point run of that point (same bytes after `point`)
  "$B" sumo --cells 150 --alpha 0.05 --transient 20 --steps 80 --density 0.3 --bus-fraction 0 \
    --seed 5 --trials 2 -o "$W/one.csv" 2>"$W/err" || fail "single run: $(cat "$W/err")"
  sed -n '6,7p' "$W/g.csv" | cut -d, -f5- >"$W/a" && sed -n '2,3p' "$W/one.csv" | cut -d, -f5- >"$W/b"
  cmp -s "$W/a" "$W/b" || fail "grid point 2 differs from the single run: $(diff "$W/a" "$W/b")"
  sed -n 2p "$W/one.csv" | grep -q '^sumo,Krauss,1.65,0,0,' || fail "single run's point column"
  # --dry-run: counts, an estimate, no output
  "$B" sumo "$D/grid.xml" --dry-run -o "$W/dry.csv" >"$W/dry" 2>"$W/err" || fail "dry run"
  grep -q '4 points x 2 trials = 8 realisations, 800 SUMO steps' "$W/dry" || fail "dry: $(cat "$W/dry")"
  grep -q 'about [0-9.]* s on one core' "$W/dry" || fail "dry estimate: $(cat "$W/dry")"
  [ ! -e "$W/dry.csv" ] && [ ! -e "$W/dry.csv.partial" ] || fail "--dry-run wrote output"
  grep -q "^SUMO_HOME=$SUMO_HOME\$" "$W/dry" || fail "dry: SUMO_HOME of the environment: $(cat "$W/dry")"
  # Debian's package sets no SUMO_HOME: busca finds it (SUMO validates schemas with it)
  env -u SUMO_HOME "$B" sumo "$D/grid.xml" --dry-run >"$W/dry" 2>"$W/err" || fail "dry run"
  grep -q '^SUMO_HOME=/usr/share/sumo (set by busca: the environment had none)$' "$W/dry" ||
    fail "dry: SUMO_HOME found: $(cat "$W/dry")"
  # stdout: the same table
  "$B" sumo "$D/grid.xml" >"$W/stdout.csv" 2>"$W/err" || fail "grid to stdout"
  cmp -s "$W/stdout.csv" "$W/g.csv" || fail "stdout table differs from -o"
  ;;
grid_resume)
  # 3000 steps: a realisation takes long enough (about 0.1-0.3 s) that the SIGINT below,
  # sent once three rows are in, lands before the eighth ends even on a busy machine
  # (with the grid's 80 steps all eight took 0.3 s and the run could end first)
  long="--steps 3000"
  "$B" sumo "$D/grid.xml" $long -o "$W/ref.csv" 2>"$W/err" || fail "reference run: $(cat "$W/err")"
  # SIGINT once three rows are in: stops after the realisation in progress, exit 130
  "$B" sumo "$D/grid.xml" $long -o "$W/i.csv" 2>"$W/err" &
  pid=$!
  n=0
  while [ "$(cat "$W/i.csv.partial" 2>/dev/null | wc -l)" -lt 4 ] && [ $n -lt 1200 ]; do
    sleep 0.05
    n=$((n + 1))
  done
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" = 130 ] || fail "interrupted run: exit $rc, wanted 130"
  grep -q 'interrupted after [3-7] of 8 realisations' "$W/err" || fail "message: $(cat "$W/err")"
  [ ! -e "$W/i.csv" ] && [ -e "$W/i.csv.partial" ] || fail "interrupted run: want only i.csv.partial"
  rows=$(($(wc -l <"$W/i.csv.partial") - 1))
  [ "$rows" -ge 3 ] && [ "$rows" -lt 8 ] || fail "interrupted run kept $rows rows"
  # a cut-off last line, as a hard kill mid-write leaves, is dropped on resume
  printf 'sumo,Krauss,1.65,3,1,15' >>"$W/i.csv.partial"
  "$B" sumo "$D/grid.xml" $long -o "$W/i.csv" 2>"$W/err" || fail "resume: $(cat "$W/err")"
  grep -q "resuming .*i.csv.partial after $rows of 8" "$W/err" || fail "resume message: $(cat "$W/err")"
  cmp -s "$W/i.csv" "$W/ref.csv" || fail "resumed table differs from an uninterrupted run"
  [ ! -e "$W/i.csv.partial" ] || fail "resume left its .partial"
  # a .partial of another run: --resume refuses it, without --resume it starts afresh
  head -3 "$W/ref.csv" | sed 's/^sumo,Krauss,/sumo,IDM,/' >"$W/o.csv.partial"
  expect_error 1 "cannot resume .*column car_following is 'IDM', this scenario has 'Krauss'" \
    "$D/grid.xml" --resume -o "$W/o.csv"
  [ -e "$W/o.csv.partial" ] && [ ! -e "$W/o.csv" ] || fail "refused resume touched files"
  "$B" sumo "$D/grid.xml" --trials 1 --steps 5 --transient 0 -o "$W/o.csv" 2>"$W/err" ||
    fail "fresh start over a foreign partial: $(cat "$W/err")"
  grep -q 'not a partial run of this one' "$W/err" || fail "no warning: $(cat "$W/err")"
  [ "$(wc -l <"$W/o.csv")" -eq 5 ] || fail "fresh start: want 4 rows"
  ;;
grid_errors)
  printf '%s\n' '<busca-scenario trials="2"><param key="cells" value="100"/>' \
    '<sweep key="trials" values="1 2"/></busca-scenario>' >"$W/trials.xml"
  expect_error 2 "trials.xml:2: trials cannot be swept" "$W/trials.xml"
  printf '%s\n' '<busca-scenario><param key="cells" value="100"/>' \
    '<param key="bus_fraction" value="0.8"/><sweep key="lanes" values="1 2"/></busca-scenario>' \
    >"$W/lanes.xml"
  expect_error 2 "lanes.xml: point 1 (lanes=2): .*bus_fraction" "$W/lanes.xml" -o "$W/l.csv"
  [ ! -e "$W/l.csv" ] && [ ! -e "$W/l.csv.partial" ] || fail "a bad grid wrote output"
  expect_error 2 "--density sets density, which .*grid.xml:7 sweeps" "$D/grid.xml" --density 0.2
  expect_error 2 "--state gives one initial state, but .*4 points" "$D/grid.xml" \
    --state "$D/one_bus.csv"
  expect_error 2 "--resume needs -o FILE" "$D/grid.xml" --resume
  expect_error 2 "--quit-on-end only applies with --gui" --quit-on-end
  expect_error 2 "no_such.xml" "$W/no_such.xml"
  ;;
fcd_loads)
  # SUMO's own FCD of the coupled run carries each bus's load (personNumber,
  # set by the controller, written by --fcd-output.params): one bus, one
  # passenger: 0 until it boards, then 1, as in the CA's FCD
  "$B" sumo --cells 200 --alpha 0 --transient 0 --steps 30 --state "$D/one_bus.csv" \
    -o "$W/s.csv" --fcd "$W/s.xml" 2>"$W/err" || fail "run: $(cat "$W/err")"
  loads=$(grep -o 'personNumber="[0-9]*"' "$W/s.xml" | uniq | tr -dc '01\n' | tr '\n' ' ')
  [ "$loads" = "0 1 " ] || fail "loads over time: '$loads'"
  [ "$(grep -c '<vehicle' "$W/s.xml")" -eq "$(grep -c 'personNumber="' "$W/s.xml")" ] ||
    fail "a bus record without personNumber"
  "$B" fcd "$W/s.xml" --cells 200 --lanes 1 --from 0 -o "$W/f.csv" 2>"$W/err" ||
    fail "busca fcd"
  python3 - "$W/f.csv" "$W/s.xml" <<'PY' || fail "load_bus"
import csv, re, sys
row = next(csv.DictReader(open(sys.argv[1])))
loads = [int(x) for x in re.findall(r'personNumber="(\d+)"', open(sys.argv[2]).read())]
assert abs(float(row["load_bus"]) - sum(loads) / len(loads)) < 1e-9, row["load_bus"]
PY
  # cars only: no load attribute at all
  "$B" sumo --cells 100 --bus-fraction 0 --transient 0 --steps 5 -o "$W/c.csv" \
    --fcd "$W/c.xml" 2>"$W/err" || fail "cars: $(cat "$W/err")"
  grep -q 'personNumber="' "$W/c.xml" && fail "a car has personNumber"
  if command -v xmllint >/dev/null 2>&1 && [ -r "$SUMO_HOME/data/xsd/fcd_file.xsd" ]; then
    X=$SUMO_HOME/data/xsd
    sed -e "s|schemaLocation=\"baseTypes.xsd\"|schemaLocation=\"$X/baseTypes.xsd\"|" \
      -e 's|\(<xsd:attribute name="slope".*/>\)|\1<xsd:attribute name="personNumber" use="optional" type="xsd:nonNegativeInteger"/>|' \
      "$X/fcd_file.xsd" >"$W/loads.xsd"
    xmllint --noout --nonet --schema "$W/loads.xsd" "$W/s.xml" 2>"$W/err" ||
      fail "SUMO's FCD: $(head -2 "$W/err")"
  fi
  ;;
outputs)
  # outputs that never harm: links stay links, FIFOs and device nodes are
  # written directly, a second run on the same -o refuses at once
  R="--cells 100 --density 0.2 --alpha 0.05 --transient 0 --steps 10"
  mkdir -p "$W/data"
  ln -s data/r.csv "$W/r.link" && ln -s data/f.xml "$W/f.link"
  "$B" sumo $R -o "$W/r.link" --fcd "$W/f.link" 2>"$W/err" || fail "links: $(cat "$W/err")"
  [ -L "$W/r.link" ] && [ -L "$W/f.link" ] || fail "a link was replaced"
  [ "$(wc -l <"$W/data/r.csv")" -eq 2 ] || fail "the CSV link's target"
  grep -q '</fcd-export>' "$W/data/f.xml" || fail "the FCD link's target"
  mkfifo "$W/f.pipe" && cat "$W/f.pipe" >"$W/f.got" &
  sleep 0.2
  "$B" sumo $R -o "$W/r2.csv" --fcd "$W/f.pipe" 2>"$W/err" || fail "FIFO: $(cat "$W/err")"
  wait
  [ -p "$W/f.pipe" ] && grep -q '</fcd-export>' "$W/f.got" || fail "SUMO's FCD through a FIFO"
  if mknod -m 666 "$W/null" c 1 3 2>/dev/null; then
    "$B" sumo $R -o "$W/null" --fcd "$W/null" 2>"$W/err" || fail "device: $(cat "$W/err")"
    [ -c "$W/null" ] || fail "the null node is no longer a device"
  fi
  # names only (ls of two directories prints their paths, which may hold "tmp")
  left=$(find "$W" -mindepth 1 \( -name '*tmp*' -o -name '*partial*' \) -print)
  [ -z "$left" ] || fail "temporary files left: $left"
  # the first run is stopped (SIGSTOP) while it holds the lock
  "$B" sumo $R --trials 6 -o "$W/two.csv" 2>"$W/first.err" &
  first=$!
  i=0
  while [ ! -s "$W/two.csv.partial" ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i + 1)); done
  kill -STOP $first
  expect_error 1 "two.csv.partial is in use by process $first (another run on the same output)" \
    $R --trials 6 -o "$W/two.csv"
  kill -CONT $first
  wait $first || fail "the first run failed: $(cat "$W/first.err")"
  [ "$(wc -l <"$W/two.csv")" -eq 7 ] && [ -z "$(sort "$W/two.csv" | uniq -d)" ] ||
    fail "the first run's table: $(wc -l <"$W/two.csv") lines"
  ;;
timeseries)
  # busca sumo --timeseries: realisation 0 per CA step in the columns of busca
  # run --timeseries (model = the car-following model), one row per step of
  # the run; the window's mean of the per-step flows is the result row's flow
  A="--cells 200 --density 0.1 --alpha 0.05 --transient 10 --steps 40"
  "$B" sumo $A --trials 2 --timeseries "$W/s.csv" -o "$W/r.csv" 2>"$W/err" ||
    fail "run: $(cat "$W/err")"
  "$B" run $A --timeseries "$W/c.csv" -o "$W/cr.csv" 2>"$W/err" || fail "CA: $(cat "$W/err")"
  [ "$(head -1 "$W/s.csv")" = "$(head -1 "$W/c.csv")" ] || fail "headers differ"
  [ "$(wc -l <"$W/s.csv")" -eq 51 ] || fail "rows: $(wc -l <"$W/s.csv")"
  python3 - "$W/s.csv" "$W/r.csv" <<'PY' || fail "series against the row"
import csv, sys
t = list(csv.DictReader(open(sys.argv[1])))
row = next(csv.DictReader(open(sys.argv[2])))
assert {r["model"] for r in t} == {"Krauss"}, {r["model"] for r in t}
assert [int(r["step"]) for r in t] == list(range(1, 51))
w = [float(r["flow"]) for r in t if int(r["step"]) > 10]
assert abs(sum(w) / len(w) - float(row["flow"])) <= 1e-9 * float(row["flow"]), (sum(w) / len(w), row["flow"])
PY
  # an unwritable series: exit 1, one line with the reason, nothing left
  "$B" sumo $A --timeseries "$W/no/dir/s.csv" -o "$W/x.csv" 2>"$W/err" && fail "accepted"
  grep -q "No such file or directory" "$W/err" || fail "no reason: $(cat "$W/err")"
  [ ! -e "$W/x.csv" ] || fail "a result file was written"
  left=$(find "$W" -mindepth 1 \( -name '*tmp*' -o -name '*partial*' \) -print)
  [ -z "$left" ] || fail "temporary files left: $left"
  ;;
gui)
  # `busca sumo --gui` runs busca-gui (libtraci) from busca's directory; without
  # a display it fails at once with one line
  [ -x "$(dirname "$B")/busca-gui" ] || fail "no busca-gui beside $B"
  DISPLAY= expect_error 2 "needs a display, and \$DISPLAY is not set" --gui --cells 100 --steps 2
  (unset DISPLAY && expect_error 2 "xvfb-run" --gui --cells 100 --steps 2) || fails=$((fails + 1))
  # a busca without busca-gui beside it says what it looked for
  cp "$B" "$W/busca"
  # (busca hands `busca sumo` to busca-sumo beside it: that one goes too)
  [ ! -e "$(dirname "$B")/busca-sumo" ] || cp "$(dirname "$B")/busca-sumo" "$W/busca-sumo"
  "$W/busca" sumo --gui --cells 100 --steps 2 >"$W/out" 2>"$W/err"
  [ $? = 1 ] && grep -q "$W/busca-gui" "$W/err" && [ "$(wc -l <"$W/err")" -eq 1 ] ||
    fail "missing busca-gui: $(cat "$W/err")"
  "$(dirname "$B")/busca-gui" sumo --help | grep -q -- --quit-on-end || fail "busca-gui --help"
  expect_error 2 "unknown option '--nope'" --gui --nope
  ;;
gui_xvfb)
  # the run in sumo-gui (under a virtual display) gives the row of the libsumo run
  command -v xvfb-run >/dev/null 2>&1 || { echo "SKIP: no xvfb-run (apt-get install xvfb xauth)"; exit 77; }
  xvfb-run -a "$B" sumo --gui --quit-on-end --cells 100 --steps 50 --transient 0 --alpha 0.05 \
    -o "$W/gui.csv" 2>"$W/err" || fail "gui run: $(cat "$W/err")"
  "$B" sumo --cells 100 --steps 50 --transient 0 --alpha 0.05 -o "$W/lib.csv" 2>"$W/err" ||
    fail "libsumo run: $(cat "$W/err")"
  [ "$(wc -l <"$W/gui.csv")" -eq 2 ] || fail "gui.csv: want a header and one row"
  cmp -s "$W/gui.csv" "$W/lib.csv" || fail "sumo-gui row differs: $(diff "$W/gui.csv" "$W/lib.csv")"
  ;;
net_cache)
  # the ring is built once into the cache and reused; rows as without the cache
  R="--cells 300 --density 0.2 --alpha 0.05 --transient 5 --steps 20 --trials 2"
  "$B" sumo $R --no-cache -o "$W/none.csv" 2>"$W/err" || fail "--no-cache run: $(cat "$W/err")"
  [ ! -e "$XDG_CACHE_HOME" ] || fail "--no-cache wrote a cache: $(ls -R "$XDG_CACHE_HOME")"
  "$B" sumo $R -o "$W/default.csv" 2>"$W/err" || fail "default cache run: $(cat "$W/err")"
  [ "$(ls "$XDG_CACHE_HOME/busca" | grep -c '^ring-L300-N1-E64-.*\.net\.xml$')" -eq 1 ] ||
    fail "default cache \$XDG_CACHE_HOME/busca: $(ls "$XDG_CACHE_HOME/busca")"
  "$B" sumo $R --net-cache "$W/nc" -o "$W/first.csv" 2>"$W/err" || fail "cold cache: $(cat "$W/err")"
  net=$(ls "$W/nc" | grep '\.net\.xml$')
  [ -n "$net" ] || fail "--net-cache: no network in $W/nc"
  touch -d '2000-01-01' "$W/nc/$net"
  "$B" sumo $R --net-cache "$W/nc" -o "$W/second.csv" --keep-files "$W/keep" 2>"$W/err" ||
    fail "warm cache: $(cat "$W/err")"
  [ "$(find "$W/nc" -name "$net" -newermt '2001-01-01' | wc -l)" -eq 0 ] ||
    fail "the cached network was built again"
  cmp -s "$W/keep/ring300_1.net.xml" "$W/nc/$net" || fail "--keep-files: not the cached network"
  for f in default first second; do
    cmp -s "$W/none.csv" "$W/$f.csv" || fail "$f.csv differs: $(diff "$W/none.csv" "$W/$f.csv")"
  done
  # a truncated entry is rebuilt
  head -c 200 "$W/nc/$net" >"$W/cut" && cat "$W/cut" >"$W/nc/$net"
  "$B" sumo $R --net-cache "$W/nc" -o "$W/third.csv" 2>"$W/err" || fail "damaged cache: $(cat "$W/err")"
  cmp -s "$W/none.csv" "$W/third.csv" || fail "third.csv differs"
  tail -c 8 "$W/nc/$net" | grep -q '</net>' || fail "damaged entry not rebuilt"
  "$B" sumo $R --net-cache "$W/nc" --dry-run >"$W/dry" 2>"$W/err" || fail "dry run"
  grep -q "^network cache=$W/nc\$" "$W/dry" || fail "dry run: $(cat "$W/dry")"
  # the engine's SUMO workers (busca sweep --jobs 2) use BUSCA_NET_CACHE; empty: no cache
  cat >"$W/g.xml" <<XML
<busca-scenario name="g" seed="5" trials="2">
  <param key="model" value="Krauss"/>
  <param key="cells" value="120"/>
  <param key="transient" value="5"/>
  <param key="steps" value="10"/>
  <sweep key="density" from="0.1" to="0.2" step="0.1"/>
</busca-scenario>
XML
  BUSCA_NET_CACHE="$W/eng" "$B" sweep "$W/g.xml" -o "$W/g.csv" --jobs 2 -q 2>"$W/err" ||
    fail "sweep with BUSCA_NET_CACHE: $(cat "$W/err")"
  ls "$W/eng" 2>/dev/null | grep -q '^ring-L120-N1-.*\.net\.xml$' ||
    fail "the workers did not use BUSCA_NET_CACHE: $(ls "$W/eng" 2>&1)"
  rm -rf "$XDG_CACHE_HOME"
  BUSCA_NET_CACHE= "$B" sweep "$W/g.xml" -o "$W/g0.csv" --jobs 2 -q 2>"$W/err" ||
    fail "sweep without a cache: $(cat "$W/err")"
  [ ! -e "$XDG_CACHE_HOME" ] || fail "BUSCA_NET_CACHE= still cached: $(ls -R "$XDG_CACHE_HOME")"
  cmp -s "$W/g.csv" "$W/g0.csv" || fail "sweep rows differ with and without the cache"
  expect_error 2 "exclude each other" $R --no-cache --net-cache "$W/nc"
  expect_error 2 "bad value '' for --net-cache" $R --net-cache ""
  : >"$W/plain"
  expect_error 1 "cannot create cache directory '$W/plain/sub': Not a directory" $R --net-cache "$W/plain/sub"
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac
[ "$fails" -eq 0 ]
