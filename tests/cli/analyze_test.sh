#!/bin/sh
# analyze_test.sh CASE BUSCA SOURCE_DIR - `busca analyze crossover` and
# `busca analyze fit` as a user runs them: known answers on synthetic CSVs,
# determinism, several inputs and separators, one-line errors with the exit
# codes of WAVE.md, no output left behind, and a small real sweep whose
# crossover lands where the paper's does.
set -u
case_name=$1
B=$2
SRC=$3
. "$SRC/tests/cli/lib.sh"

# step.csv: 9 x values 10^(-3 + i/4), 3 trials each; y = 2 (+-0.01) below
# i = 4, 1 (+-0.01) from there: x* = 10^(-3 + 3.5/4) = 10^-2.125 by the
# midpoint rule (halfway, interpolated in log10 x), 10^-2.25 or 10^-2 by the
# authors' (the first of two equal gradients: 10^-2.25); a second group
# (model=sumo) drops at i = 6.
make_step() {
  awk 'BEGIN { print "model,x,trial,y"
    for (g = 0; g < 2; g++) for (i = 0; i < 9; i++) for (t = 0; t < 3; t++) {
      base = (i < (g ? 6 : 4)) ? 2 : 1; d = (t == 0) ? 0.01 : (t == 1 ? -0.01 : 0)
      printf "%s,%.17g,%d,%.17g\n", g ? "sumo" : "ca", 10 ^ (-3 + i / 4), t, base + d } }' >step.csv
}

# line.csv: x = 1..5, y = 2, 4, 5, 4, 5 (slope 0.6, intercept 2.2, r^2 0.6,
# se(slope) = sqrt(0.08), t(0.975, 3) = 3.182446305284263), twice (groups
# a and b, b shifted by +1), and a group c with y = 10^(1 + 2x).
make_line() {
  printf 'g,x,y\na,1,2\na,2,4\na,3,5\na,4,4\na,5,5\nb,1,3\nb,2,5\nb,3,6\nb,4,5\nb,5,6\n' >line.csv
  printf 'c,1,1000\nc,2,100000\nc,3,10000000\nc,4,1000000000\n' >>line.csv
}

case $case_name in
help)
  "$B" analyze --help >h.txt || fail "busca analyze --help exited non-zero"
  grep -q "^usage: busca analyze crossover" h.txt || fail "no crossover usage line"
  grep -q "busca analyze fit" h.txt || fail "no fit usage line"
  for opt in -x -y --by --where --separator --rule midpoint authors --boot --seed --level \
    --min-change --threshold --x-scale --trial-column --log10-x --log10-y --means --xmin \
    --xmax -o numpy.gradient bootstrap "Exit status: 0 success, 1 "; do
    grep -q -- "$opt" h.txt || fail "--help does not mention $opt"
  done
  "$B" --help | grep -q "analyze" || fail "busca --help does not list analyze"
  echo "ok: busca analyze --help documents both analyses and every option"
  ;;
crossover)
  make_step
  "$B" analyze crossover step.csv -x x -y y --by model -o c.csv || fail "crossover"
  [ "$(head -1 c.csv)" = "model,x,y,x_star,x_star_lo,x_star_hi,trials,points,rule,status,plateau_before,plateau_after,change,scale,boot,boot_found,resample" ] ||
    fail "header: $(head -1 c.csv)"
  [ "$(wc -l <c.csv)" -eq 3 ] || fail "one row per group: $(cat c.csv)"
  near "ca x*" "$(column c.csv x_star 1)" 0.007498942093 1e-12
  near "sumo x*" "$(column c.csv x_star 2)" 0.02371373706 1e-11
  [ "$(column c.csv status 1)" = found ] || fail "status $(column c.csv status 1)"
  [ "$(column c.csv rule 1)" = midpoint ] || fail "rule"
  [ "$(column c.csv trials 1)" = 3 ] && [ "$(column c.csv points 1)" = 9 ] || fail "counts"
  [ "$(column c.csv scale 1)" = log ] || fail "a log-spaced axis"
  [ "$(column c.csv resample 1)" = trials ] || fail "paired trials"
  near "plateau before" "$(column c.csv plateau_before 1)" 2 1e-12
  near "plateau after" "$(column c.csv plateau_after 1)" 1 1e-12
  # the step is sharp: every replicate finds it between the same two x
  lo=$(column c.csv x_star_lo 1)
  hi=$(column c.csv x_star_hi 1)
  awk -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(lo > 10^-2.25 && hi < 10^-2 && lo <= hi) }' ||
    fail "interval $lo .. $hi"
  # the authors' rule: a grid value
  "$B" analyze crossover step.csv -x x -y y --by model --rule authors --boot 0 >a.csv ||
    fail "authors"
  near "authors x*" "$(column a.csv x_star 1)" 0.005623413252 1e-12
  near "authors gradient" "$(column a.csv change 1)" -0.5 1e-12
  [ -z "$(column a.csv x_star_lo 1)" ] && [ "$(column a.csv boot 1)" = 0 ] || fail "--boot 0"
  # a threshold above the gradient: no x*
  "$B" analyze crossover step.csv -x x -y y --rule authors --threshold 0.5 --boot 0 >t.csv ||
    fail "threshold"
  [ "$(column t.csv status 1)" = below_threshold ] && [ -z "$(column t.csv x_star 1)" ] ||
    fail "threshold: $(cat t.csv)"
  # a change below --min-change: no x*
  "$B" analyze crossover step.csv -x x -y y --where model=ca --min-change 1.5 --boot 0 >m.csv ||
    fail "min-change"
  [ "$(column m.csv status 1)" = small_change ] || fail "min-change: $(cat m.csv)"
  "$B" analyze crossover step.csv -x x -y y --where model=ca --min-change 49% --boot 0 >m.csv
  [ "$(column m.csv status 1)" = found ] || fail "49 %: $(cat m.csv)"
  # the same seed gives the same bytes; another seed other intervals, the same x*
  "$B" analyze crossover step.csv -x x -y y --by model -o c2.csv || fail "again"
  cmp -s c.csv c2.csv || fail "not deterministic"
  "$B" analyze crossover step.csv -x x -y y --by model --seed 9 -o c3.csv || fail "seed"
  [ "$(column c3.csv x_star 1)" = "$(column c.csv x_star 1)" ] || fail "x* depends on the seed"
  # ';' input (xml2csv.py) read with ',' input as one table
  sed 's/,/;/g' step.csv >semi.csv
  "$B" analyze crossover semi.csv -x x -y y --by model --boot 0 >s.csv || fail "semicolon"
  near "';' x*" "$(column s.csv x_star 1)" 0.007498942093 1e-12
  # no trial column: rows resampled on their own
  cut -d, -f1,2,4 step.csv >notrial.csv
  "$B" analyze crossover notrial.csv -x x -y y --by model --boot 50 >n.csv || fail "no trial"
  [ "$(column n.csv resample 1)" = rows ] || fail "resample: $(cat n.csv)"
  # --xmin/--xmax restrict the axis; a linear scale interpolates in x
  "$B" analyze crossover step.csv -x x -y y --where model=ca --x-scale linear --boot 0 >l.csv
  near "linear x*" "$(column l.csv x_star 1)" 0.0075 1e-3
  awk -v x="$(column l.csv x_star 1)" 'BEGIN { exit !(x > 0.0075) }' || fail "linear midpoint"
  "$B" analyze crossover step.csv -x x -y y --where model=ca --xmax 10^-1.5 --boot 0 >r.csv
  [ "$(column r.csv points 1)" = 7 ] || fail "--xmax: $(cat r.csv)"
  echo "ok: crossover x*, plateaus, rules, thresholds, determinism, separators"
  ;;
fit)
  make_line
  "$B" analyze fit line.csv -x x -y y --by g --where g=a --where g=b -o f.csv || fail "fit"
  [ "$(head -1 f.csv)" = "g,x,y,n,slope,slope_se,slope_lo,slope_hi,intercept,intercept_se,intercept_lo,intercept_hi,r2,s,level,data" ] ||
    fail "header: $(head -1 f.csv)"
  near slope "$(column f.csv slope 1)" 0.6 1e-9
  near intercept "$(column f.csv intercept 1)" 2.2 1e-9
  near r2 "$(column f.csv r2 1)" 0.6 1e-9
  near "slope se" "$(column f.csv slope_se 1)" 0.2828427125 1e-9
  near "slope lo" "$(column f.csv slope_lo 1)" -0.3001317453 1e-8
  near "slope hi" "$(column f.csv slope_hi 1)" 1.500131745 1e-8
  near "b intercept" "$(column f.csv intercept 2)" 3.2 1e-9
  [ "$(column f.csv n 1)" = 5 ] && [ "$(column f.csv data 1)" = rows ] || fail "n, data"
  # log10 y: y = 10^(1 + 2x) is the line 1 + 2x, r^2 = 1
  "$B" analyze fit line.csv -x x -y y --where g=c --log10-y >l.csv || fail "log10"
  near "log slope" "$(column l.csv slope 1)" 2 1e-12
  near "log intercept" "$(column l.csv intercept 1)" 1 1e-12
  near "log r2" "$(column l.csv r2 1)" 1 1e-12
  [ "$(column l.csv y 1)" = "log10(y)" ] || fail "y name: $(cat l.csv)"
  # means: one point per x; the two groups' rows together average to b - 0.5
  "$B" analyze fit line.csv -x x -y y --where g=a --where g=b --means >m.csv || fail "means"
  near "means intercept" "$(column m.csv intercept 1)" 2.7 1e-9
  [ "$(column m.csv n 1)" = 5 ] && [ "$(column m.csv data 1)" = means ] || fail "means n"
  # --level
  "$B" analyze fit line.csv -x x -y y --where g=a --level 0.9 >v.csv || fail "level"
  near "90 % slope lo" "$(column v.csv slope_lo 1)" -0.06563169734 1e-8
  echo "ok: fit slope, intercept, r^2, standard errors and t intervals"
  ;;
errors)
  make_step
  make_line
  EXPECT_RC=2
  expect_error "unknown column 'speed' for -y in step.csv: allowed are model, x, trial, y" \
    "$B" analyze crossover step.csv -x x -y speed
  expect_error "unknown column 'density' for --by" "$B" analyze fit line.csv -x x -y y --by density
  expect_error "unknown column 'run' for --trial-column" \
    "$B" analyze crossover step.csv -x x -y y --trial-column run
  expect_error "unknown option '--bogus' for crossover" "$B" analyze crossover step.csv -x x -y y --bogus
  expect_error "unknown option '--log10-y' for crossover" \
    "$B" analyze crossover step.csv -x x -y y --log10-y
  expect_error "unknown option '--rule' for fit" "$B" analyze fit line.csv -x x -y y --rule authors
  expect_error "bad value 'median' for --rule: allowed are midpoint, authors" \
    "$B" analyze crossover step.csv -x x -y y --rule median
  expect_error "'-1' for --boot" "$B" analyze crossover step.csv -x x -y y --boot -1
  expect_error "'1.5' for --level" "$B" analyze fit line.csv -x x -y y --level 1.5
  expect_error "'lots' for --min-change" "$B" analyze crossover step.csv -x x -y y --min-change lots
  expect_error "'cubic' for --x-scale" "$B" analyze crossover step.csv -x x -y y --x-scale cubic
  expect_error "--xmin 2 must not be above --xmax 1" "$B" analyze fit line.csv -x x -y y --xmin 2 --xmax 1
  expect_error "missing -y" "$B" analyze fit line.csv -x x
  expect_error "no input" "$B" analyze fit -x x -y y
  expect_error "unknown analysis 'fitt': allowed are crossover, fit" "$B" analyze fitt line.csv
  expect_error "missing what to do" "$B" analyze
  expect_error "'alpha' for --where: allowed is COLUMN=VALUE" \
    "$B" analyze fit line.csv -x x -y y --where alpha
  EXPECT_RC=1
  expect_error "line.csv:2: value 'a' of column 'g' (-x) is not a number" \
    "$B" analyze fit line.csv -x g -y y
  expect_error "g=a: y vs x: 2 points: a line with errors needs at least 3" \
    "$B" analyze fit line.csv -x x -y y --by g --xmax 2
  expect_error "model=ca: y vs x: 2 x values: a crossover needs at least 3" \
    "$B" analyze crossover step.csv -x x -y y --by model --xmax 0.002
  expect_error "every x is 3" "$B" analyze fit line.csv -x x -y y --xmin 3 --xmax 3
  printf 'x,y\n1,1\n2,0\n3,-1\n' >neg.csv
  expect_error "neg.csv:3: y 0: --log10 needs values > 0" "$B" analyze fit neg.csv -x x -y y --log10-y
  expect_error "a log axis needs every x > 0" \
    "$B" analyze crossover neg.csv -x y -y x --x-scale log
  expect_error "no rows left after --where model=bus" \
    "$B" analyze crossover step.csv -x x -y y --where model=bus
  expect_error "missing.csv" "$B" analyze fit missing.csv -x x -y y
  # nothing is left behind, an existing output is kept
  echo keep >keep.csv
  expect_error "2 points" "$B" analyze fit line.csv -x x -y y --by g --xmax 2 -o keep.csv
  [ "$(cat keep.csv)" = keep ] || fail "a failed analysis replaced keep.csv"
  expect_error "no-such-dir" "$B" analyze fit line.csv -x x -y y --where g=a -o no-such-dir/f.csv
  leftovers=$(ls -A | grep -v -e '^keep.csv$' -e '^out.txt$' -e '^err.txt$' -e '^step.csv$' \
    -e '^line.csv$' -e '^neg.csv$' || true)
  [ -z "$leftovers" ] || fail "files left behind: $leftovers"
  ;;
paper_rho04)
  # busca's rows on the authors' grid and window (L = 500, f_B = 1, rho = 0.4,
  # alpha = geomspace(1e-4, 1, 49), 1000 + 3000 steps, 50 trials, seed 1;
  # made by `busca sweep` at commit 4ea5332, columns cut to these four; 45 s
  # on 2 threads): the authors' procedure gives the paper's 10^-1.91, exactly
  # the grid value 10^(-4 + 25/12) = 10^-1.9167 as on their own code; the
  # halfway point of the drop is lower, near 10^-1.97
  P=$SRC/tests/data/analysis/authors-grid-rho0.4.csv
  "$B" analyze crossover "$P" -x alpha -y speed --by density_requested --rule authors -o a.csv ||
    fail "authors"
  near "authors x*" "$(column a.csv x_star 1)" 0.01211527659 1e-11
  [ "$(column a.csv trials 1)" = 50 ] && [ "$(column a.csv points 1)" = 49 ] || fail "counts"
  "$B" analyze crossover "$P" -x alpha -y speed --by density_requested -o m.csv || fail "midpoint"
  awk -v x="$(column m.csv x_star 1)" -v lo="$(column m.csv x_star_lo 1)" -v hi="$(column m.csv x_star_hi 1)" \
    'BEGIN { l = log(x) / log(10); exit !(l > -2.0 && l < -1.94 && lo < x && x < hi) }' ||
    fail "midpoint: $(sed -n 2p m.csv)"
  echo "ok: the authors' rule on busca's rows gives the paper's 10^-1.917"
  ;;
real_sweep)
  # fig-speed-vs-alpha.xml reduced (6 trials, 500 + 1500 steps, rho 0.4 and
  # 0.6, log10 alpha step 0.1): at rho = 0.4 the speed drops from ~1.1 to the
  # platoon's 0.47 near alpha = 10^-2 (the paper: 10^-1.91 by its rule); at
  # rho = 0.6 there is no clear transition (the paper: none for rho >= 0.6)
  sed -e 's/trials="50"/trials="6"/' -e 's/key="transient" value="3000"/key="transient" value="500"/' \
    -e 's/key="steps" value="3000"/key="steps" value="1500"/' \
    -e 's/values="0.1 0.2 0.3 0.4 0.5 0.6 0.7"/values="0.4 0.6"/' -e 's/count="41"/count="21"/' \
    "$SRC/scenarios/fig-speed-vs-alpha.xml" >sva.xml
  grep -q 'values="0.4 0.6"' sva.xml && grep -q 'count="21"' sva.xml || fail "sed did not apply"
  "$B" sweep sva.xml --threads 2 --quiet -o sva.csv || fail "sweep"
  "$B" analyze crossover sva.csv -x alpha -y speed --by density_requested -o m.csv || fail "midpoint"
  "$B" analyze crossover sva.csv -x alpha -y speed --by density_requested --rule authors \
    -o a.csv || fail "authors"
  cat m.csv a.csv
  for f in m.csv a.csv; do
    [ "$(column $f density_requested 1)" = 0.4 ] || fail "$f: first group"
    [ "$(column $f status 1)" = found ] || fail "$f: rho 0.4: $(sed -n 2p $f)"
    [ "$(column $f trials 1)" = 6 ] && [ "$(column $f resample 1)" = trials ] || fail "$f trials"
    awk -v x="$(column $f x_star 1)" -v lo="$(column $f x_star_lo 1)" -v hi="$(column $f x_star_hi 1)" \
      'BEGIN { l = log(x) / log(10); exit !(l > -2.3 && l < -1.7 && lo <= x && x <= hi &&
               log(hi / lo) / log(10) < 0.4) }' || fail "$f: rho 0.4: x* $(sed -n 2p $f)"
    [ -z "$(column $f x_star 2)" ] || fail "$f: a crossover at rho 0.6: $(sed -n 3p $f)"
  done
  awk -v b="$(column m.csv plateau_before 1)" -v a="$(column m.csv plateau_after 1)" \
    'BEGIN { exit !(b > 0.9 && b < 1.3 && a > 0.44 && a < 0.52) }' ||
    fail "plateaus: $(sed -n 2p m.csv)"
  echo "ok: the reduced sweep's crossover at rho = 0.4 is near 10^-2, none at rho = 0.6"
  ;;
*)
  fail "no such case: $case_name"
  ;;
esac
exit 0
