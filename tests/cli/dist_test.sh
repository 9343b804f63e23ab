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

# A CA grid of 10 points x 20 trials that takes a few seconds (a minute
# under ASan).
cat >grid.xml <<'XML'
<busca-scenario name="dist" seed="3" trials="20">
  <param key="cells" value="400"/>
  <param key="transient" value="500"/>
  <param key="steps" value="2000"/>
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
shards)
  # busca sweep --shard I/N for every I, merged: the unsharded bytes
  "$B" sweep small.xml --threads 1 -q -o ref.csv || fail "reference sweep"
  for n in 1 3 4 20; do
    rm -f part-*.csv
    i=0
    while [ $i -lt $n ]; do
      "$B" sweep small.xml --shard $i/$n -q -o part-$i.csv || fail "shard $i/$n"
      i=$((i + 1))
    done
    [ "$(head -1 part-0.csv)" = "$(head -1 ref.csv),shard,realisations" ] || fail "shard header"
    [ "$(sed -n 2p part-0.csv | awk -F, '{ print $(NF - 1) "," $NF }')" = "0/$n,18" ] ||
      fail "shard columns: $(sed -n 2p part-0.csv)"
    "$B" merge -q part-*.csv -o merged.csv || fail "merge of $n shards"
    cmp merged.csv ref.csv || fail "$n shards merged differ from the unsharded run"
    echo "ok: busca sweep --shard I/$n, merged: the unsharded bytes"
  done
  # a shard to stdout is the same shard file
  "$B" sweep small.xml --shard 2/4 -q >stdout.csv || fail "shard to stdout"
  "$B" sweep small.xml --shard 2/4 -q -o part.csv || fail "shard 2/4"
  cmp stdout.csv part.csv || fail "shard to stdout differs"
  # a killed shard resumes; a .partial of another shard is not extended
  "$B" sweep grid.xml --threads 1 -q -o gref.csv || fail "grid reference"
  "$B" sweep grid.xml --shard 1/2 -q -o g1.csv &
  pid=$!
  sleep 1.5
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  [ -f g1.csv.partial ] && echo "killed shard 1/2 kept $(($(wc -l <g1.csv.partial) - 1)) rows"
  "$B" sweep grid.xml --shard 1/2 -o g1.csv 2>err.txt || fail "shard rerun: $(cat err.txt)"
  cat err.txt
  "$B" sweep grid.xml --shard 0/2 -q -o g0.csv || fail "shard 0/2"
  "$B" merge -q g0.csv g1.csv -o gm.csv || fail "merge grid shards"
  cmp gm.csv gref.csv || fail "killed, resumed shard merged differs"
  echo "ok: a killed shard resumes, merged: the unsharded bytes"
  sed '$d' part.csv | sed '$d' >other.csv.partial
  "$B" sweep small.xml --shard 1/4 -o other.csv 2>err.txt || fail "shard over another shard's partial"
  grep -q "is not a partial run of this scenario" err.txt || fail "no warning: $(cat err.txt)"
  "$B" sweep small.xml --shard 1/4 -q -o want.csv
  cmp other.csv want.csv || fail "shard 1/4 extended shard 2/4's rows"
  echo "ok: $(head -1 err.txt)"
  EXPECT_RC=2 expect_error "bad value '4/4' for --shard: allowed is I/N with 0 <= I < N" "$B" sweep small.xml --shard 4/4
  EXPECT_RC=2 expect_error "bad value '1/0' for --shard" "$B" sweep small.xml --shard 1/0
  EXPECT_RC=2 expect_error "bad value 'x' for --shard" "$B" sweep small.xml --shard x
  ;;
mpi)
  [ -n "$MPIEXEC" ] || { echo "skip: busca built without MPI"; exit 77; }
  # OpenMPI's own allocations are never freed: no leak checks under mpirun
  # OpenMPI's session directory in the work directory: concurrent mpiruns
  # race to create the shared /tmp/ompi.HOST.UID
  mkdir -p "$WORK/.ompi"
  MPI="env OMPI_MCA_orte_tmpdir_base=$WORK/.ompi ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 $MPIEXEC --oversubscribe --bind-to none"
  "$B" sweep grid.xml --threads 1 -q -o ref.csv || fail "reference sweep"
  for n in 2 4; do
    mkdir run$n
    (cd run$n && $MPI -n $n "$B" sweep ../grid.xml -o out.csv 2>err.txt) ||
      fail "mpirun -n $n: $(cat run$n/err.txt)"
    cmp run$n/out.csv ref.csv || fail "mpirun -n $n differs from --threads 1"
    [ "$(ls run$n)" = "err.txt
out.csv" ] || fail "mpirun -n $n left other files: $(ls run$n)"
    [ "$(wc -l <run$n/err.txt)" -eq 1 ] || fail "mpirun -n $n printed: $(cat run$n/err.txt)"
    echo "ok: mpirun -n $n gives the --threads 1 bytes: $(cat run$n/err.txt)"
  done
  # stdout: only rank 0 writes
  $MPI -n 3 "$B" sweep small.xml -q >stdout.csv || fail "mpirun to stdout"
  "$B" sweep small.xml --threads 1 -q -o small.csv
  cmp stdout.csv small.csv || fail "mpirun to stdout differs"
  # a shard under mpirun is the same shard
  $MPI -n 2 "$B" sweep small.xml --shard 1/4 -q -o mshard.csv || fail "mpirun --shard"
  "$B" sweep small.xml --shard 1/4 -q -o shard.csv
  cmp mshard.csv shard.csv || fail "mpirun --shard 1/4 differs"
  echo "ok: mpirun to stdout, and with --shard"
  # rank 0's output is in use: every rank ends, one line names the holder
  # (a long holder, stopped once it holds the lock, so that it cannot finish
  # before mpirun tries: a fixed delay raced with fast machines)
  "$B" sweep grid.xml --threads 1 --steps 100000000 -q -o busy.csv 2>holder.txt &
  holder=$!
  i=0
  while [ ! -e busy.csv.partial ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
  [ -e busy.csv.partial ] || fail "the holder did not start: $(cat holder.txt)"
  kill -STOP $holder
  $MPI -n 2 "$B" sweep small.xml -o busy.csv >out.txt 2>err.txt
  rc=$?
  kill -KILL $holder 2>/dev/null
  wait $holder 2>/dev/null
  rm -f busy.csv.partial
  [ $rc -ne 0 ] || fail "mpirun on an output in use succeeded"
  grep -q "busy.csv.partial is in use by process $holder" err.txt || fail "no holder named: $(cat err.txt)"
  echo "ok: output in use: $(grep busca err.txt)"
  # a failing realisation on some rank: rank 0 prints its one-line error
  # (dry-run only checks; a bad point is caught before MPI starts)
  $MPI -n 2 "$B" sweep small.xml --dry-run >dry.txt 2>err.txt || fail "mpirun --dry-run"
  "$B" sweep small.xml --dry-run >dry1.txt || fail "--dry-run"
  cmp dry.txt dry1.txt || fail "dry-run under mpirun printed: $(cat dry.txt)"
  ;;
mpi_sumo)
  # a mixed CA + SUMO grid: mpirun -n 2 and shards give the --jobs 1 bytes
  [ -n "$MPIEXEC" ] || { echo "skip: busca built without MPI"; exit 77; }
  [ -x "$(dirname "$B")/busca-sumo" ] || { echo "skip: busca built without SUMO"; exit 77; }
  # OpenMPI's session directory in the work directory: concurrent mpiruns
  # race to create the shared /tmp/ompi.HOST.UID
  mkdir -p "$WORK/.ompi"
  MPI="env OMPI_MCA_orte_tmpdir_base=$WORK/.ompi ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 $MPIEXEC --oversubscribe --bind-to none"
  cat >mix.xml <<'XML'
<busca-scenario name="mix" seed="3" trials="2">
  <param key="cells" value="100"/>
  <param key="alpha" value="0.05"/>
  <param key="transient" value="20"/>
  <param key="steps" value="100"/>
  <sweep key="model" values="ca Krauss IDM"/>
  <sweep key="density" values="0.1 0.3"/>
</busca-scenario>
XML
  "$B" sweep mix.xml --jobs 1 -q -o ref.csv || fail "mixed grid, --jobs 1"
  $MPI -n 2 "$B" sweep mix.xml -o mpi.csv 2>err.txt || fail "mpirun -n 2: $(cat err.txt)"
  cmp mpi.csv ref.csv || fail "mixed grid under mpirun -n 2 differs from --jobs 1"
  echo "ok: mixed grid, mpirun -n 2 = --jobs 1: $(tail -1 err.txt)"
  "$B" sweep mix.xml --shard 0/2 -q -o p0.csv || fail "shard 0/2"
  $MPI -n 2 "$B" sweep mix.xml --shard 1/2 -q -o p1.csv || fail "shard 1/2 under mpirun"
  "$B" merge -q p0.csv p1.csv -o merged.csv || fail "merge"
  cmp merged.csv ref.csv || fail "mixed grid shards merged differ"
  echo "ok: mixed grid shards (one under mpirun) merged = --jobs 1"
  ;;
mpi_sigkill)
  # kill -9 one rank of mpirun -n 2 at a random moment (OpenMPI ends the
  # job), rerun under mpirun: the bytes of an uninterrupted run
  [ -n "$MPIEXEC" ] || { echo "skip: busca built without MPI"; exit 77; }
  # OpenMPI's own allocations are never freed: no leak checks under mpirun
  # OpenMPI's session directory in the work directory: concurrent mpiruns
  # race to create the shared /tmp/ompi.HOST.UID
  mkdir -p "$WORK/.ompi"
  MPI="env OMPI_MCA_orte_tmpdir_base=$WORK/.ompi ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0 $MPIEXEC --oversubscribe --bind-to none"
  t0=$(now_ms)
  "$B" sweep grid.xml --threads 2 -q -o ref.csv || fail "reference sweep"
  t=$(($(now_ms) - t0))
  seed=${BUSCA_TEST_SEED:-$(($(date +%s) % 100000))}
  echo "reference: $t ms; random delays from seed $seed (BUSCA_TEST_SEED reproduces them)"
  for frac in $(awk -v s="$seed" 'BEGIN { srand(s); for (i = 0; i < 2; i++) printf "%.3f ", 0.2 + 0.6 * rand() }'); do
    for victim in 0 1; do
      rm -f out.csv out.csv.partial
      $MPI -n 2 "$B" sweep grid.xml -q -o out.csv >/dev/null 2>err.txt &
      mp=$!
      # the ranks are mpirun's children; wait until both run
      k=0
      while [ "$(pgrep -P $mp | wc -l)" -lt 2 ] && [ $k -lt 200 ]; do sleep 0.05; k=$((k + 1)); done
      delay=$(awk -v f="$frac" -v t="$t" 'BEGIN { printf "%.3f", f * t / 1000 + 1 }')
      sleep "$delay"
      pid=
      for c in $(pgrep -P $mp); do
        tr '\0' '\n' </proc/$c/environ 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$victim" && pid=$c
      done
      [ -n "$pid" ] && kill -9 "$pid"
      wait $mp
      rc=$?
      kept=none
      if [ -f out.csv.partial ]; then
        is_prefix out.csv.partial ref.csv
        kept="$(($(wc -l <out.csv.partial) - 1)) rows"
      fi
      echo "rank $victim killed after $delay s (mpirun exit $rc), out.csv.partial: $kept"
      $MPI -n 2 "$B" sweep grid.xml -q -o out.csv 2>err.txt || fail "rerun: $(cat err.txt)"
      cmp out.csv ref.csv || fail "resumed MPI output differs from an uninterrupted run"
      echo "ok: rerun under mpirun gives the uninterrupted bytes"
    done
  done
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
