#!/bin/sh
# scripts_test.sh CASE BUSCA SOURCE_DIR - the helper scripts of scenarios/ on
# synthetic CSVs with known answers.
#   joins: scenarios/joins.awk (where one curve joins a reference curve)
#   fine_merge: scenarios/results-stage.sh's fine_merge (the SUMO alpha* rows of claims.sh)
set -u
case_name=$1
B=$2
SRC=$3
. "$SRC/tests/cli/lib.sh"
: "$B"

# j.csv: x = 0.4 ... 0.9, 3 trials, groups alpha = a (the reference, y = 1) and
# alpha = b (y = 0.6, 0.7, 0.8, 0.9, 0.995, 1.005, the same in every trial);
# a third alpha (c) and a second f (f = 2, where y_b = 2) must be ignored.
# B - A changes sign between 0.8 and 0.9: x_equal = 0.8 + 0.1 / 2 = 0.85; within
# 1 % from x = 0.8 on, within 15 % from 0.7 on. Rows below xmin = 0.5 are dropped.
make_joins() {
  awk 'BEGIN { print "f,alpha,trial,x,y"; split("0.6 0.7 0.8 0.9 0.995 1.005", yb, " ")
    for (i = 1; i <= 6; i++) for (t = 0; t < 3; t++) { x = 0.3 + i / 10
      printf "1,a,%d,%.1f,1\n1,b,%d,%.1f,%s\n1,c,%d,%.1f,7\n2,b,%d,%.1f,2\n", t, x, t, x, yb[i], t, x, t, x } }' >j.csv
}

case $case_name in
joins)
  J=$SRC/scenarios/joins.awk
  make_joins
  awk -F, -v x=x -v y=y -v col=alpha -v a=a -v b=b -v xmin=0.5 -v where=f=1 -f "$J" j.csv >o.csv || fail "joins.awk exited non-zero"
  [ "$(head -1 o.csv)" = "y,a,b,tol,trials,points,x_equal,x_equal_lo,x_equal_hi,x_within,x_within_lo,x_within_hi" ] ||
    fail "header: $(head -1 o.csv)"
  [ "$(wc -l <o.csv)" -eq 2 ] || fail "one row: $(cat o.csv)"
  near "x_equal" "$(column o.csv x_equal 1)" 0.85 1e-9
  near "x_equal_lo" "$(column o.csv x_equal_lo 1)" 0.85 1e-9
  near "x_equal_hi" "$(column o.csv x_equal_hi 1)" 0.85 1e-9
  near "x_within" "$(column o.csv x_within 1)" 0.8 1e-9
  [ "$(column o.csv trials 1)" = 3 ] && [ "$(column o.csv points 1)" = 5 ] || fail "counts: $(cat o.csv)"
  awk -F, -v x=x -v y=y -v col=alpha -v a=a -v b=b -v xmin=0.5 -v where=f=1 -v tol=0.15 -f "$J" j.csv >o2.csv || fail "tol 0.15"
  near "x_within (15 %)" "$(column o2.csv x_within 1)" 0.7 1e-9
  # noise: trial 0 of b is 0.002 lower, trial 1 0.002 higher at every x: the
  # estimate stays at 0.85 and lies inside its interval; the same seed gives the
  # same bytes
  awk -F, 'NR > 1 && $2 == "b" { $5 += ($3 == 0 ? -0.002 : ($3 == 1 ? 0.002 : 0)) } { print }' OFS=, j.csv >n.csv
  awk -F, -v x=x -v y=y -v col=alpha -v a=a -v b=b -v where=f=1 -v seed=7 -f "$J" n.csv >n1.csv || fail "noisy run"
  awk -F, -v x=x -v y=y -v col=alpha -v a=a -v b=b -v where=f=1 -v seed=7 -f "$J" n.csv >n2.csv || fail "noisy run again"
  cmp -s n1.csv n2.csv || fail "not deterministic: $(cat n1.csv n2.csv)"
  near "noisy x_equal" "$(column n1.csv x_equal 1)" 0.85 1e-9
  awk -F, 'NR == 2 { exit !($8 != "" && $9 != "" && $8 <= $7 && $7 <= $9 && $8 < $9) }' n1.csv ||
    fail "interval does not hold the estimate or is empty: $(cat n1.csv)"
  # no crossing: x_equal empty; a missing column: exit 1, one line on stderr
  awk -F, -v x=x -v y=y -v col=alpha -v a=a -v b=c -v where=f=1 -v boot=10 -f "$J" j.csv >o3.csv || fail "no crossing"
  [ -z "$(column o3.csv x_equal 1)" ] && [ -z "$(column o3.csv x_within 1)" ] || fail "found a crossing in parallel curves: $(cat o3.csv)"
  if awk -F, -v x=nope -v y=y -v col=alpha -v a=a -v b=b -f "$J" j.csv >o4.csv 2>e.txt; then fail "a missing column was accepted"; fi
  [ "$(wc -l <e.txt)" -eq 1 ] && grep -q "column" e.txt || fail "error message: $(cat e.txt)"
  echo "ok: joins.awk finds x_equal 0.85 and x_within 0.8 / 0.7, deterministic intervals, no crossing, errors"
  ;;
fine_merge)
  # scenarios/results-stage.sh's fine_merge (claims.sh rows 6-9, sumo-figures.sh): per
  # density the rows of the file with the most trials there (fine pass, fine24, fine40);
  # columns by name in the fine pass's order; increasing density
  . "$SRC/scenarios/results-stage.sh"
  mkdir -p d/sumo
  printf 'density_requested,alpha,trial,speed\n0.2,0.1,0,1\n0.4,0.1,0,2\n0.6,0.1,0,3\n' >d/sumo/sumo-alpha-star-fine-K.csv
  printf 'speed,trial,density_requested,alpha,extra\n9,0,0.4,0.1,x\n8,1,0.4,0.1,y\n' >d/sumo/sumo-alpha-star-fine40-K-0.4.csv
  printf 'density_requested,alpha,trial,speed\n0.1,0.1,0,5\n' >d/sumo/sumo-alpha-star-fine40-K-0.1.csv
  # a 24-trial rerun at 0.6 (more rows than the fine pass there) and one at 0.4 (fewer than
  # the 40-trial file there)
  printf 'density_requested,alpha,trial,speed\n0.6,0.1,0,6\n0.6,0.1,1,7\n' >d/sumo/sumo-alpha-star-fine24-K-0.6.csv
  printf 'density_requested,alpha,trial,speed\n0.4,0.1,0,4\n' >d/sumo/sumo-alpha-star-fine24-K-0.4.csv
  : >d/sumo/sumo-alpha-star-fine40-K-0.6.csv.partial
  fine_merge d K m.csv
  printf 'density_requested,alpha,trial,speed\n0.1,0.1,0,5\n0.2,0.1,0,1\n0.4,0.1,0,9\n0.4,0.1,1,8\n0.6,0.1,0,6\n0.6,0.1,1,7\n' >want.csv
  cmp m.csv want.csv || fail "fine_merge: $(cat m.csv)"
  fine_merge d none n.csv
  [ ! -e n.csv ] || fail "fine_merge wrote $(cat n.csv) for a model without files"
  rm d/sumo/sumo-alpha-star-fine-K.csv d/sumo/sumo-alpha-star-fine24-K-*.csv
  fine_merge d K o.csv
  # the first rerun in name order (fine40-K-0.1) gives the columns
  [ "$(head -1 o.csv)" = "density_requested,alpha,trial,speed" ] && [ "$(sed -n 3p o.csv)" = "0.4,0.1,0,9" ] && [ "$(wc -l <o.csv)" -eq 4 ] ||
    fail "fine_merge without a fine pass: $(cat o.csv)"
  echo "ok: fine_merge takes each density from the file with the most trials there"
  ;;
*)
  fail "unknown case $case_name"
  ;;
esac
