#!/bin/sh
# plot_test.sh CASE BUSCA SOURCE_DIR - `busca plot` as a user runs it: the
# averaged series (exact, through --table), figures in SVG, PDF and PNG,
# legend entries and placement, filters, ';'-separated input, one-line
# errors with the exit codes of WAVE.md (2 a bad command line, 1 an input
# that cannot be used), and no output left behind by a failure.
set -u
case_name=$1
B=$2
SRC=$3
DATA=$SRC/tests/data/plot
MEANS=$DATA/means.csv
EXPECT_RC=2 # usage errors; input errors set EXPECT_RC=1 for their checks
. "$SRC/tests/cli/lib.sh"

case $case_name in
help)
  "$B" plot --help >h.txt || fail "busca plot --help exited non-zero"
  grep -q "^usage: busca plot" h.txt || fail "no usage line"
  grep -q "standard error" h.txt || fail "--help does not say the bars are standard errors"
  grep -q "Exit status: 0 success, 1 " h.txt || fail "--help does not give the exit codes"
  for opt in -x -y --by --where --separator --mean --raw --no-errors --dashed --logx --logy \
    --xlabel --ylabel --title --xmin --xmax --ymin --ymax --width --height --table -o --format \
    --legend --legend-title --name --label --font-size --no-markers --no-grid; do
    grep -q -- "$opt" h.txt || fail "--help does not mention $opt"
  done
  "$B" --help | grep -q "plot" || fail "busca --help does not list plot"
  echo "ok: busca plot --help documents every option"
  ;;
table_means)
  # trials of a point averaged: mean, standard error s/sqrt(n), n; rows in
  # any order; series sorted by value; a point of one row has no error
  "$B" plot "$MEANS" -x density_requested -y flow --by alpha --table >t.csv || fail "table"
  cat >want.csv <<'EOF'
alpha,density_requested,flow,flow_se,n
0.01,0.1,0.3,0.05773502691896258,3
0.01,0.2,0.6,0.1,2
0.1,0.1,0.1,,1
0.1,0.2,0.3,0.05,2
EOF
  same_table t.csv want.csv
  # --raw keeps every row, sorted by x within the series, input order on ties
  "$B" plot "$MEANS" -x density_requested -y flow --by alpha --raw --table -o r.csv || fail raw
  cat >want.csv <<'EOF'
alpha,density_requested,flow,flow_se,n
0.01,0.1,0.2,,1
0.01,0.1,0.4,,1
0.01,0.1,0.3,,1
0.01,0.2,0.5,,1
0.01,0.2,0.7,,1
0.1,0.1,0.1,,1
0.1,0.2,0.25,,1
0.1,0.2,0.35,,1
EOF
  same_table r.csv want.csv
  # no --by: one series over all rows; a quoted field with a comma is one field
  "$B" plot "$MEANS" -x density_requested -y flow --mean --table >a.csv || fail "no --by"
  cat >want.csv <<'EOF'
density_requested,flow,flow_se,n
0.1,0.25,0.06454972243679029,4
0.2,0.45,0.09789450103725608,4
EOF
  same_table a.csv want.csv
  echo "ok: --table gives the means, standard errors and counts computed by hand"
  ;;
stored_tables)
  # --table byte for byte as the busca before src/analysis wrote it (commit
  # 80c0024), on a stored sweep of 5 trials a point
  S5=$DATA/sweep5.csv
  "$B" plot "$S5" -x alpha -y flow --by density_requested --table >f.csv || fail "flow"
  cmp f.csv "$DATA/sweep5-flow.table.csv" || fail "flow table differs: $(cat f.csv)"
  "$B" plot "$S5" -x density -y t_cap --by alpha --table >t.csv || fail "t_cap"
  cmp t.csv "$DATA/sweep5-tcap.table.csv" || fail "t_cap table differs: $(cat t.csv)"
  "$B" plot "$S5" -x alpha -y wait_mean_min --raw --table >r.csv || fail "raw"
  cmp r.csv "$DATA/sweep5-raw.table.csv" || fail "raw table differs: $(cat r.csv)"
  echo "ok: --table output is byte-identical to the stored tables"
  ;;
missing_values)
  # an empty y (t_cap never reached) is a missing value: left out of the mean
  "$B" plot "$MEANS" -x density_requested -y t_cap --by alpha --table >t.csv || fail "t_cap"
  cat >want.csv <<'EOF'
alpha,density_requested,t_cap,t_cap_se,n
0.01,0.1,200,100,2
0.01,0.2,300,100,2
0.1,0.1,50,,1
0.1,0.2,70,10,2
EOF
  same_table t.csv want.csv
  echo "ok: empty fields are skipped, not averaged as zeros"
  ;;
filters)
  # --where: the same column twice means either value, other columns all
  "$B" plot "$MEANS" -x density_requested -y flow --by alpha --where alpha=0.01 --table \
    >w.csv || fail "where"
  [ "$(cut -d, -f1 w.csv | sort -u | tr '\n' ' ')" = "0.01 alpha " ] ||
    fail "one series: $(cat w.csv)"
  "$B" plot "$MEANS" -x density_requested -y flow --by alpha --where alpha=1e-2 \
    --where alpha=10^-1 --table >w.csv || fail "where or"
  [ "$(wc -l <w.csv)" -eq 5 ] || fail "either alpha: $(cat w.csv)"
  "$B" plot "$MEANS" -x density_requested -y flow --where density_requested=0.1 \
    --where alpha=0.100000001 --table >w.csv || fail "where and"
  [ "$(sed -n 2p w.csv)" = "0.1,0.1,,1" ] || fail "both columns: $(cat w.csv)"
  # within 1e-5 relative matches (0.01000004), a difference in the fourth digit does not
  "$B" plot "$MEANS" -x density_requested -y flow --where alpha=0.01000004 --table >w.csv ||
    fail "where rounded"
  printf 'density_requested,flow,flow_se,n\n0.1,0.3,0.05773502691896258,3\n0.2,0.6,0.1,2\n' \
    >want.csv
  same_table w.csv want.csv
  EXPECT_RC=1 expect_error "no rows left after --where alpha=0.01001" \
    "$B" plot "$MEANS" -x density_requested -y flow --where alpha=0.01001 --table
  "$B" plot "$MEANS" -x density_requested -y flow --by note --where note="a, quoted" --table \
    >w.csv || fail "where text"
  [ "$(sed -n 2p w.csv)" = '"a, quoted",0.2,0.5,,1' ] || fail "text value: $(cat w.csv)"
  echo "ok: --where filters numerically (10^E, 1e-5 relative), as text, OR within a column"
  ;;
figures)
  # one code path, three formats: told by the extension, or by --format
  "$B" sweep "$SRC/tests/data/cli/small_sweep.xml" --threads 1 --quiet -o s.csv || fail "sweep"
  P="s.csv -x density_requested -y flow --by alpha"
  "$B" plot $P --title "small sweep" -o fd.svg || fail "plot svg"
  "$B" plot $P -o fd.pdf || fail "plot pdf"
  "$B" plot $P --width 640 --height 400 -o fd.png || fail "plot png"
  "$B" plot $P --format png -o fd.img || fail "plot --format png"
  "$B" plot $P --format pdf -o - >stdout.pdf || fail "plot pdf to stdout"
  "$B" plot $P -o - >stdout.svg || fail "plot svg to stdout"
  is_figure svg fd.svg
  is_figure svg stdout.svg # "-" is SVG by default
  is_figure pdf fd.pdf
  is_figure pdf stdout.pdf
  is_figure png fd.png
  is_figure png fd.img
  [ "$(png_size fd.png)" = "640 400" ] || fail "fd.png is not 640 x 400: $(png_size fd.png)"
  # the SVG's words in plain text: title, axis labels, the legend's entries
  grep -q '<title>small sweep</title>' fd.svg || fail "title"
  grep -q '^x: density ρ (vehicles/cell)$' fd.svg || fail "x label from the column: $(grep '^x:' fd.svg)"
  grep -q '^series: α = 10^−2$' fd.svg || fail "legend α = 10^−2: $(grep series: fd.svg)"
  grep -q '^series: α = 10^−1$' fd.svg || fail "legend α = 10^−1"
  [ "$(grep -c '^series:' fd.svg)" -eq 2 ] || fail "expected 2 legend entries"
  echo "ok: SVG, PDF and PNG from the extension or --format; PNG size; legend words"
  ;;
legend)
  "$B" sweep "$SRC/tests/data/cli/small_sweep.xml" --threads 1 --quiet -o s.csv || fail "sweep"
  # three --by columns: one compact entry per series; known columns get symbols,
  # model and car_following show their values
  "$B" plot s.csv -x density_requested -y flow --by model --by car_following --by alpha \
    -o three.svg || fail "three --by"
  grep -q '^series: CA, NaSch, α = 10^−2$' three.svg || fail "three --by: $(grep series: three.svg)"
  # --name renames a column, --label one value's part, --legend-title heads it
  "$B" plot s.csv -x density_requested -y flow --by alpha --by model --name alpha="arrival rate" \
    --label model=ca="cellular automaton" --legend-title "f_{B} = 1" --legend below \
    -o named.svg || fail "--name/--label"
  grep -q '^series: arrival rate = 10^−2, cellular automaton$' named.svg ||
    fail "--name/--label: $(grep series: named.svg)"
  grep -q '^legend: f_B = 1$' named.svg || fail "--legend-title: $(grep legend: named.svg)"
  "$B" plot s.csv -x density_requested -y flow --by alpha --label "alpha=10^-1=α = 0.1 (high)" \
    --name alpha= -o l.svg || fail "--label with 10^E"
  grep -q '^series: α = 0.1 (high)$' l.svg || fail "--label 10^-1: $(grep series: l.svg)"
  grep -q '^series: 10^−2$' l.svg || fail "--name alpha= leaves the value: $(grep series: l.svg)"
  # an empty --label drops the part; a series whose parts are all dropped has no entry
  "$B" plot s.csv -x density_requested -y flow --by alpha --label alpha=0.01= -o d.svg ||
    fail "--label empty"
  [ "$(grep -c '^series:' d.svg)" -eq 1 ] || fail "empty label: $(grep series: d.svg)"
  for where in best top-right top-left bottom-right bottom-left outside below none; do
    "$B" plot s.csv -x density_requested -y flow --by alpha --legend $where -o p.png ||
      fail "--legend $where"
  done
  # --dashed, --logx, --no-errors, --no-markers, --no-grid, --font-size draw
  "$B" plot s.csv -x alpha -y speed --by density_requested --dashed 0.6 --logx --no-errors \
    --no-markers --no-grid --font-size 16 --xlabel "arrival rate" -o sa.pdf || fail "options"
  echo "ok: legend entries from symbols, --name, --label, --legend-title, every placement"
  ;;
errors)
  S="$MEANS -x density_requested -y flow"
  expect_error "unknown column 'flo' for -y" "$B" plot $S -y flo -o o.svg
  expect_error "allowed are model, point, trial, density_requested, alpha, flow, t_cap, note" \
    "$B" plot $S --by alfa -o o.svg
  expect_error "unknown column 'x' for --where" "$B" plot $S --where x=1 -o o.svg
  # the inputs cannot be used: exit 1
  EXPECT_RC=1
  expect_error "no rows left after --where alpha=0.5" "$B" plot $S --where alpha=0.5 -o o.svg
  expect_error "value 'ca' of column 'model' (-x) is not a number" \
    "$B" plot "$MEANS" -x model -y flow -o o.svg
  expect_error "bad_number.csv:2: value 'fast'" \
    "$B" plot "$DATA/bad_number.csv" -x density_requested -y flow -o o.svg
  expect_error "bad_fields.csv:3: 2 fields, the header has 3" \
    "$B" plot "$DATA/bad_fields.csv" -x density_requested -y flow -o o.svg
  expect_error "missing.csv" "$B" plot missing.csv -x a -y b -o o.svg
  : >empty.csv
  expect_error "empty.csv: empty file" "$B" plot empty.csv -x a -y b -o o.svg
  EXPECT_RC=2
  expect_error "missing -y" "$B" plot "$MEANS" -x density_requested -o o.svg
  expect_error "no output file" "$B" plot $S
  expect_error "cannot tell the figure format of 'o.jpg': allowed extensions are .svg, .pdf, .png" \
    "$B" plot $S -o o.jpg
  expect_error "cannot tell the figure format of 'o'" "$B" plot $S -o o
  expect_error "bad value 'eps' for --format: allowed are svg, pdf, png" "$B" plot $S --format eps -o o.svg
  expect_error "bad value 'middle' for --legend: allowed are best, top-right" "$B" plot $S \
    --legend middle -o o.svg
  expect_error "bad value 'alpha' for --name: allowed is COLUMN=TEXT" "$B" plot $S --by alpha \
    --name alpha -o o.svg
  expect_error "bad value 'alpha=0.1' for --label: allowed is COLUMN=VALUE=TEXT" "$B" plot $S \
    --by alpha --label alpha=0.1 -o o.svg
  expect_error "bad value 'model' for --label: model is not a --by column" "$B" plot $S \
    --by alpha --label model=ca=CA -o o.svg
  expect_error "no series has alpha=0.5" "$B" plot $S --by alpha --label alpha=0.5=x -o o.svg
  expect_error "'2' for --font-size" "$B" plot $S --font-size 2 -o o.svg
  expect_error "no input" "$B" plot -x a -y b -o o.svg
  expect_error "unknown option '--bogus'" "$B" plot $S --bogus -o o.svg
  expect_error "needs a value" "$B" plot $S -o
  expect_error "'10' for --width" "$B" plot $S --width 10 -o o.svg
  expect_error "'1e9' for --height" "$B" plot $S --height 1e9 -o o.svg
  expect_error "'abc' for --xmin" "$B" plot $S --xmin abc -o o.svg
  expect_error "'inf' for --ymax" "$B" plot $S --ymax inf -o o.svg
  expect_error "--xmin 1 must be below --xmax 0" "$B" plot $S --xmin 1 --xmax 0 -o o.svg
  expect_error "--logy needs positive" "$B" plot $S --logy --ymin 0 -o o.svg
  expect_error "'alpha' for --where: allowed is COLUMN=VALUE" "$B" plot $S --where alpha -o o.svg
  expect_error "--dashed '0' needs --by" "$B" plot $S --dashed 0 -o o.svg
  expect_error "must be a --by column" "$B" plot $S --by alpha --dashed model=ca -o o.svg
  expect_error "no series has alpha=0.5" "$B" plot $S --by alpha --dashed 0.5 -o o.svg
  expect_error "'ab' for --separator" "$B" plot $S --separator ab -o o.svg
  expect_error "'\"' for --separator" "$B" plot $S --separator '"' -o o.svg
  ;;
separator)
  # ';' (SUMO's xml2csv.py) detected from the header line, or given; the
  # table is the same as from the ',' file
  "$B" plot "$MEANS" -x density_requested -y flow --by alpha --table >comma.csv || fail comma
  sed -e 's/,/;/g' -e 's/"a; quoted"/"a, quoted"/' "$MEANS" >semi.csv
  "$B" plot semi.csv -x density_requested -y flow --by alpha --table >auto.csv || fail auto
  cmp -s comma.csv auto.csv || fail "detected ';' differs: $(cat auto.csv)"
  "$B" plot semi.csv -x density_requested -y flow --by alpha --separator ';' --table >set.csv ||
    fail "--separator ;"
  cmp -s comma.csv set.csv || fail "--separator ';' differs"
  "$B" plot semi.csv "$MEANS" -x density_requested -y flow --by note --where note="a, quoted" \
    --table >mixed.csv || fail "mixed"
  [ "$(sed -n 2p mixed.csv)" = '"a, quoted",0.2,0.5,0,2' ] || fail "mixed: $(cat mixed.csv)"
  # forcing ',' on the ';' file: one column, so -x is unknown
  expect_error "unknown column 'density_requested' for -x in semi.csv" \
    "$B" plot semi.csv -x density_requested -y flow --separator , --table
  tr ';' '\t' <semi.csv >tab.csv
  "$B" plot tab.csv -x density_requested -y flow --by alpha --separator tab --table >tab.out ||
    fail "tab"
  cmp -s comma.csv tab.out || fail "tab differs"
  # a file as SUMO's xml2csv.py writes it (from busca run --fcd: 6 buses, 4 times)
  "$B" plot "$DATA/xml2csv_fcd.csv" -x timestep_time -y vehicle_speed --by vehicle_type \
    --table >fcd.csv || fail "xml2csv"
  [ "$(wc -l <fcd.csv)" -eq 5 ] && [ "$(sed -n 2p fcd.csv)" = "bus,0,16.67,0,6" ] ||
    fail "xml2csv table: $(cat fcd.csv)"
  echo "ok: ';' and tab separated inputs give the same table"
  ;;
no_partial_output)
  echo keep >keep.svg
  expect_error "unknown column" "$B" plot "$MEANS" -x density_requested -y nope -o keep.svg
  [ "$(cat keep.svg)" = keep ] || fail "a failed plot replaced keep.svg"
  EXPECT_RC=1 expect_error "no rows left" "$B" plot "$MEANS" -x density_requested -y flow \
    --where alpha=7 -o new.svg
  [ ! -e new.svg ] || fail "a failed plot left new.svg"
  EXPECT_RC=1 expect_error "not a number" "$B" plot "$DATA/bad_number.csv" -x density_requested -y flow \
    --table -o new.csv
  [ ! -e new.csv ] || fail "a failed --table left new.csv"
  if "$B" plot "$MEANS" -x density_requested -y flow -o no-such-dir/p.svg 2>err.txt; then
    fail "writing into a missing directory succeeded"
  fi
  [ "$(wc -l <err.txt)" -eq 1 ] && grep -q "no-such-dir" err.txt || fail "message: $(cat err.txt)"
  leftovers=$(ls -A | grep -v -e '^keep.svg$' -e '^out.txt$' -e '^err.txt$' || true)
  [ -z "$leftovers" ] || fail "files left behind: $leftovers"
  echo "ok: failed plots leave no output and keep existing files"
  ;;
*)
  fail "no such case: $case_name"
  ;;
esac
exit 0
