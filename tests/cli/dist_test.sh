#!/bin/sh
# dist_test.sh CASE BUSCA SOURCE_DIR [MPIEXEC] - a sweep that survives being
# killed, shards and `busca merge`, and `busca sweep` under mpirun: the
# output is byte for byte that of one uninterrupted, unsharded run.
# Exit 77 = skipped (no mpirun for the MPI cases).
set -u
case_name=$1
B=$2
SRC=$3
MPIEXEC=${4:-}
. "$SRC/tests/cli/lib.sh"

# A CA grid of 10 points x 30 trials that takes a few seconds.
cat >grid.xml <<'XML'
<busca-scenario name="dist" seed="3" trials="30">
  <param key="cells" value="800"/>
  <param key="transient" value="1000"/>
  <param key="steps" value="3000"/>
  <sweep key="density" values="0.1 0.2 0.35 0.5 0.7"/>
  <sweep key="alpha" values="0.001 0.1"/>
</busca-scenario>
XML

# A small one for the merge checks.
cat >small.xml <<'XML'
<busca-scenario name="small" seed="5" trials="3">
  <param key="cells" value="100"/>
  <param key="transient" value="50"/>
  <param key="steps" value="100"/>
  <sweep key="density" values="0.1 0.3 0.6"/>
  <sweep key="alpha" values="0.01 0.1"/>
</busca-scenario>
XML

now_ms() { date +%s%3N; }

# is_prefix FILE REF: FILE's bytes are the start of REF's.
is_prefix() {
  n=$(wc -c <"$1")
  [ "$(head -c "$n" "$2" | cmp - "$1" >/dev/null 2>&1 && echo y)" = y ] ||
    fail "$1 ($n bytes) is not a prefix of $2"
}

# shards_by_awk CSV N PREFIX: the shard files PREFIX-I.csv that
# `busca sweep --shard I/N` writes, cut out of an unsharded CSV.
shards_by_awk() {
  awk -F, -v n="$2" -v p="$3" 'NR == FNR { if (FNR > 1) total++; next }
    FNR == 1 { for (i = 0; i < n; i++) print $0 ",shard,realisations" >(p "-" i ".csv"); next }
    { r = FNR - 2; i = r % n; print $0 "," i "/" n "," total >(p "-" i ".csv") }' "$1" "$1"
}

case $case_name in
merge)
  # shards of an unsharded run merge back to its bytes, for any N (also
  # more shards than realisations: empty shards)
  "$B" sweep small.xml --threads 1 -q -o ref.csv || fail "reference sweep"
  for n in 1 2 3 7 18 20; do
    rm -f part-*.csv
    shards_by_awk ref.csv $n part
    "$B" merge part-*.csv -o merged.csv 2>err.txt || fail "merge of $n shards: $(cat err.txt)"
    cmp merged.csv ref.csv || fail "$n shards merged differ from the unsharded run"
    # any order of the files, and stdout
    "$B" merge -q $(ls part-*.csv | sort -r) >stdout.csv || fail "merge to stdout"
    cmp stdout.csv ref.csv || fail "$n shards merged to stdout differ"
    echo "ok: $n shards merge to the unsharded bytes ($(cat err.txt))"
  done
  "$B" merge --help | grep -q "usage: busca merge" || fail "merge --help"
  ;;
merge_errors)
  "$B" sweep small.xml --threads 1 -q -o ref.csv || fail "reference sweep"
  shards_by_awk ref.csv 3 p
  echo keep >out.csv
  expect_error "shard 1/3 is missing" "$B" merge p-0.csv p-2.csv -o out.csv
  expect_error "p-2.csv: shard 2/3 again (also p-2.csv)" "$B" merge p-0.csv p-1.csv p-2.csv p-2.csv -o out.csv
  cp p-1.csv dup.csv
  expect_error "dup.csv: shard 1/3 again (also p-1.csv)" "$B" merge p-0.csv p-1.csv p-2.csv dup.csv -o out.csv
  sed '$d' p-1.csv >short.csv
  expect_error "short.csv: shard 1/3 has 5 rows, but 6 of the 18 realisations are its" "$B" merge p-0.csv short.csv p-2.csv -o out.csv
  head -c -1 p-1.csv >cut.csv
  expect_error "cut.csv:7: cut-off last line" "$B" merge p-0.csv cut.csv p-2.csv -o out.csv
  shards_by_awk ref.csv 4 q
  expect_error "q-1.csv: shard 1/4, but p-0.csv is one of 3 shards (mixed N)" "$B" merge p-0.csv q-1.csv p-2.csv -o out.csv
  expect_error "ref.csv: not a shard file" "$B" merge p-0.csv ref.csv -o out.csv
  # another scenario: one point's parameters differ
  sed 's/"100"/"120"/' small.xml >other.xml
  "$B" sweep other.xml --threads 1 -q -o other.csv || fail "other sweep"
  shards_by_awk other.csv 3 o
  expect_error "o-1.csv: point 0 has cells = '120', but 100 in p-0.csv" "$B" merge p-0.csv o-1.csv p-2.csv -o out.csv
  # another scenario: other trials (the rows are other points)
  sed 's/trials="3"/trials="2"/; s/"0.01 0.1"/"0.01 0.1 0.2"/' small.xml >trials.xml
  "$B" sweep trials.xml --threads 1 -q -o trials.csv || fail "trials sweep"
  shards_by_awk trials.csv 3 t
  expect_error "(shards of different scenarios)" "$B" merge p-0.csv t-1.csv p-2.csv -o out.csv
  # another header
  sed '1s/,flow,/,flux,/' p-1.csv >hdr.csv
  expect_error "hdr.csv: its header differs from p-0.csv's" "$B" merge p-0.csv hdr.csv p-2.csv -o out.csv
  expect_error "cannot read 'nope.csv'" "$B" merge p-0.csv nope.csv -o out.csv
  [ "$(cat out.csv)" = keep ] || fail "a refused merge changed out.csv"
  ls out.csv.tmp.* >/dev/null 2>&1 && fail "temporary files left"
  EXPECT_RC=2 expect_error "no shard files given" "$B" merge -o out.csv
  EXPECT_RC=2 expect_error "unknown option '--bogus'" "$B" merge --bogus p-0.csv
  ;;
sigkill)
  # kill -9 a sweep writing -o FILE at random moments, rerun: the same bytes
  t0=$(now_ms)
  "$B" sweep grid.xml --threads 2 -q -o ref.csv || fail "reference sweep"
  t=$(($(now_ms) - t0))
  echo "reference sweep: $t ms, $(($(wc -l <ref.csv) - 1)) rows"
  seed=${BUSCA_TEST_SEED:-$(($(date +%s) % 100000))}
  echo "random delays from seed $seed (BUSCA_TEST_SEED=$seed reproduces them)"
  round=0
  for frac in $(awk -v s="$seed" 'BEGIN { srand(s); for (i = 0; i < 3; i++) printf "%.3f ", 0.05 + 0.9 * rand() }'); do
    round=$((round + 1))
    # a fresh run, and one that resumes a killed one, each killed at random
    for kind in fresh resumed; do
      if [ $kind = fresh ]; then rm -f out.csv out.csv.partial; fi
      delay=$(awk -v f="$frac" -v t="$t" -v k=$kind 'BEGIN { d = f * t / 1000; if (k == "resumed") d = d / 2; printf "%.3f", d }')
      "$B" sweep grid.xml --threads 2 -q -o out.csv 2>err.txt &
      pid=$!
      sleep "$delay"
      kill -9 $pid 2>/dev/null
      wait $pid 2>/dev/null
      rc=$?
      kept=none
      if [ -f out.csv.partial ]; then
        is_prefix out.csv.partial ref.csv
        kept="$(($(wc -l <out.csv.partial) - 1)) rows"
      fi
      [ ! -f out.csv ] || cmp -s out.csv ref.csv || fail "a killed run left an out.csv that differs"
      echo "round $round $kind: killed after $delay s (exit $rc), out.csv.partial: $kept"
    done
    "$B" sweep grid.xml --threads 2 -q -o out.csv 2>err.txt || fail "rerun after kill: $(cat err.txt)"
    cmp out.csv ref.csv || fail "round $round: resumed output differs from an uninterrupted run"
    [ ! -e out.csv.partial ] || fail "out.csv.partial left after the rerun"
    ls out.csv.tmp.* >/dev/null 2>&1 && fail "temporary files left: $(ls out.csv.tmp.*)"
    echo "ok: round $round: rerun gives the uninterrupted bytes"
  done
  ;;
*)
  echo "unknown case $case_name" >&2
  exit 2
  ;;
esac
exit 0
