#!/bin/sh
# cosim_cli.sh BUSCA CASE WORKDIR DATADIR - `busca sumo` command-line cases.
# Each case checks exit codes, one-line error messages and output files.
set -u
B=$1 CASE=$2 W=$3 D=$4
rm -rf "$W" && mkdir -p "$W" || exit 1
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect_error EXIT WORD ARGS...: exit status EXIT and one stderr line with WORD
expect_error() {
  want=$1 word=$2
  shift 2
  "$B" sumo "$@" >"$W/out" 2>"$W/err"
  rc=$?
  [ "$rc" = "$want" ] || fail "busca sumo $*: exit $rc, wanted $want"
  grep -q -- "$word" "$W/err" || fail "busca sumo $*: no '$word' in: $(cat "$W/err")"
  [ "$(wc -l <"$W/err")" -eq 1 ] || fail "busca sumo $*: not one line: $(cat "$W/err")"
}

case $CASE in
help)
  "$B" sumo --help >"$W/help" || fail "--help exit status"
  for w in --car-following --step-length --sigma --state --fcd --spacetime --gui --keep-files \
    --density --trials; do
    grep -q -- "$w" "$W/help" || fail "--help does not mention $w"
  done
  ;;
bad_values)
  expect_error 2 "bad step length 0 s" --step-length 0
  expect_error 2 "bad step length 1 s" --step-length 1.0
  expect_error 2 "unknown car-following model 'Foo'" --car-following Foo
  expect_error 2 "allowed is a number in \[0, 1\]" --sigma 2
  expect_error 2 "bad value 'x' for --sigma" --sigma x
  expect_error 2 "unknown option '--nope'" --nope
  expect_error 2 "density" --density 2
  expect_error 2 "unknown <sumo> attribute 'car_follow'" "$D/bad_sumo_attr.xml"
  expect_error 1 "no_such_state.csv" --state "$W/no_such_state.csv"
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
gui)
  # libsumo cannot run sumo-gui: a clear error, not an abort
  expect_error 2 "libtraci" --gui --cells 100 --steps 2
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac
[ "$fails" -eq 0 ]
