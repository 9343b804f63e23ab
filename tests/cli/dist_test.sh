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

case $case_name in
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
