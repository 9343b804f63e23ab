#!/bin/sh
# outputs_test.sh CASE BUSCA SOURCE_DIR - outputs that never harm, as a user
# meets them: FIFOs, device nodes, symlinks, dangling links, stdout, a full
# disk and two runs on one output, for every command that writes a file.
# Device nodes are made with mknod inside the test's own directory (never
# the system's /dev). Exit 77 = skipped (not root: no mknod, no mount).
set -u
case_name=$1
B=$2
SRC=$3
DATA=$SRC/tests/data/cli
. "$SRC/tests/cli/lib.sh"

RUN="--cells 100 --lanes 2 --bus-fraction 0.5 --density 0.3 --alpha 0.1 --transient 0 --steps 20"

# node NAME MAJOR MINOR: a private character device, or skip.
node() {
  mknod -m 666 "$1" c "$2" "$3" 2>/dev/null || { echo "skip: mknod needs root"; exit 77; }
}

# is_char NAME MAJOR MINOR: still that character device.
is_char() {
  [ -c "$1" ] || fail "$1 is no longer a character device: $(ls -l "$1")"
  [ "$(stat -c '%t,%T' "$1")" = "$(printf '%x,%x' "$2" "$3")" ] || fail "$1 changed device"
}

# read_fifo NAME OUT: a background reader copying FIFO NAME into OUT.
read_fifo() {
  mkfifo "$1" || fail "mkfifo $1"
  # bounded: a busca that fails before opening the FIFO would leave the
  # reader (and the wait after it) blocked for ever
  timeout 120 cat "$1" >"$2" &
}

case $case_name in
fifo)
  # every output of busca run into its own FIFO: each reader gets the bytes
  for f in r t ts st fcd; do read_fifo $f.pipe $f.got; done
  "$B" run $RUN -o r.pipe --trajectory t.pipe --timeseries ts.pipe --spacetime st.pipe \
    --fcd fcd.pipe || fail "busca run into FIFOs"
  wait
  for f in r t ts st fcd; do [ -p $f.pipe ] || fail "$f.pipe is no longer a FIFO"; done
  [ "$(wc -l <r.got)" -eq 2 ] || fail "result rows through the FIFO: $(wc -l <r.got)"
  [ "$(wc -l <t.got)" -eq $((21 * 60 + 1)) ] || fail "trajectory rows $(wc -l <t.got)"
  [ "$(wc -l <ts.got)" -eq 21 ] || fail "time series rows $(wc -l <ts.got)"
  [ "$(od -An -tx1 -N8 st.got | tr -d ' ')" = 89504e470d0a1a0a ] || fail "PNG through the FIFO"
  tail -1 fcd.got | grep -q "</fcd-export>" || fail "FCD through the FIFO"
  # busca sweep, busca fcd, busca plot and busca net into FIFOs
  read_fifo s.pipe s.got
  "$B" sweep "$DATA/small_sweep.xml" -o s.pipe -q || fail "busca sweep into a FIFO"
  wait
  [ "$(wc -l <s.got)" -eq 13 ] && [ ! -e s.pipe.partial ] || fail "sweep through a FIFO"
  "$B" run $RUN --fcd ca.xml -o r.csv || fail run
  read_fifo fr.pipe fr.got
  read_fifo fts.pipe fts.got
  "$B" fcd ca.xml --cells 100 --lanes 2 -o fr.pipe --timeseries fts.pipe || fail "busca fcd"
  wait
  # the time series: header + steps 1..20 (timestep 0 is no step)
  [ "$(wc -l <fr.got)" -eq 2 ] && [ "$(wc -l <fts.got)" -eq 21 ] || fail "busca fcd via FIFOs"
  read_fifo p.pipe p.got
  "$B" plot s.got -x density_requested -y flow -o p.pipe || fail "busca plot into a FIFO"
  wait
  grep -q "</svg>" p.got || fail "plot through the FIFO"
  if command -v netconvert >/dev/null 2>&1; then
    read_fifo n.pipe n.got
    "$B" net --cells 50 -o n.pipe || fail "busca net into a FIFO"
    wait
    grep -q "<net " n.got || fail "network through the FIFO"
  fi
  [ -z "$(ls -A | grep tmp)" ] || fail "temporary files left: $(ls -A)"
  echo "ok: run, sweep, fcd, plot and net write into FIFOs, which stay FIFOs"
  ;;
device)
  # a private node of /dev/null's device stays a device whatever writes it
  node null 1 3
  "$B" run $RUN -o null --trajectory null --timeseries null --fcd null --spacetime null ||
    fail "busca run into a null device"
  is_char null 1 3
  "$B" sweep "$DATA/small_sweep.xml" -o null -q || fail "busca sweep into a null device"
  [ ! -e null.partial ] || fail "sweep made null.partial"
  "$B" run $RUN --fcd ca.xml -o r.csv || fail run
  "$B" fcd ca.xml --cells 100 --lanes 2 -o null --timeseries null || fail "busca fcd -o null"
  "$B" plot r.csv -x density_requested -y flow -o null || fail "busca plot -o null"
  if command -v netconvert >/dev/null 2>&1; then
    "$B" net --cells 50 -o null || fail "busca net -o null"
  fi
  is_char null 1 3
  # through a symlink as well
  ln -s null null.link
  "$B" run $RUN -o null.link || fail "busca run into a link to a device"
  [ -L null.link ] || fail "null.link is no longer a link"
  is_char null 1 3
  echo "ok: a private 1,3 node stays a device after run, sweep, fcd, plot and net"
  ;;
symlink)
  mkdir -p data sub
  echo old >data/r.csv
  chmod 640 data/r.csv
  ln -s ../data/r.csv sub/r.link
  ln -s sub/r.link r.csv
  "$B" run $RUN -o r.csv || fail "busca run -o a link"
  [ -L r.csv ] && [ -L sub/r.link ] || fail "the links were replaced"
  [ "$(wc -l <data/r.csv)" -eq 2 ] || fail "the link's target was not written"
  [ "$(stat -c %a data/r.csv)" = 640 ] || fail "mode $(stat -c %a data/r.csv), want 640"
  ln -s data/s.csv s.csv
  echo old >data/s.csv
  "$B" sweep "$DATA/small_sweep.xml" -o s.csv -q || fail "busca sweep -o a link"
  [ -L s.csv ] && [ "$(wc -l <data/s.csv)" -eq 13 ] || fail "sweep through a link"
  [ ! -e s.csv.partial ] && [ ! -e data/s.csv.partial ] || fail ".partial left"
  ln -s data/p.svg p.svg
  "$B" plot data/s.csv -x density_requested -y flow -o p.svg || fail "busca plot -o a link"
  [ -L p.svg ] && grep -q "</svg>" data/p.svg || fail "plot through a link"
  [ -z "$(ls -A . data sub | grep tmp)" ] || fail "temporary files left: $(ls -A . data sub)"
  echo "ok: symlinks stay links, their targets are replaced whole with their mode"
  ;;
dangling)
  mkdir out
  ln -s out/made.csv r.csv
  ln -s out/made.xml f.xml
  "$B" run $RUN -o r.csv --fcd f.xml || fail "busca run -o a dangling link"
  [ -L r.csv ] && [ -f out/made.csv ] && [ "$(wc -l <out/made.csv)" -eq 2 ] ||
    fail "the dangling link's target was not created"
  [ -L f.xml ] && tail -1 out/made.xml | grep -q "</fcd-export>" || fail "FCD via a dangling link"
  ln -s loop.b loop.a
  ln -s loop.a loop.b
  expect_error "Too many levels of symbolic links" "$B" run $RUN -o loop.a
  echo "ok: a dangling link creates its target; a loop is refused"
  ;;
stdout)
  "$B" run $RUN -o - >r.csv || fail "busca run -o -"
  [ "$(wc -l <r.csv)" -eq 2 ] || fail "-o - rows"
  "$B" run $RUN --fcd - -o r2.csv >f.xml || fail "busca run --fcd -"
  tail -1 f.xml | grep -q "</fcd-export>" || fail "--fcd - on stdout"
  "$B" sweep "$DATA/small_sweep.xml" -o - -q >s.csv || fail "busca sweep -o -"
  [ "$(wc -l <s.csv)" -eq 13 ] || fail "sweep -o - rows"
  "$B" run $RUN | cat >p.csv || fail "busca run into a pipe"
  cmp -s p.csv r.csv || fail "the pipe got other bytes"
  mkdir d
  expect_error "cannot write 'd': Is a directory" "$B" run $RUN -o d
  echo "ok: -o - and pipes get the output; a directory is refused"
  ;;
full)
  # a full device: the reason in one line, exit 1, nothing else touched
  node full 1 7
  ln -s full full.link
  for out in full full.link; do
    EXPECT_RC=1 expect_error "No space left on device" "$B" run $RUN -o $out
    EXPECT_RC=1 expect_error "No space left on device" "$B" run $RUN -o r.csv --trajectory $out
    EXPECT_RC=1 expect_error "No space left on device" "$B" sweep "$DATA/small_sweep.xml" -o $out -q
  done
  [ ! -e r.csv ] || fail "r.csv written although the run failed"
  is_char full 1 7
  # a full file system (a small tmpfs of our own): the old file is kept
  mkdir small
  mount -t tmpfs -o size=256k tmpfs small 2>/dev/null || { echo "skip: cannot mount tmpfs"; exit 77; }
  trap 'umount "$WORK/small" 2>/dev/null; rm -rf "$WORK"' EXIT
  echo keep >small/t.csv
  echo keep >small/s.csv
  dd if=/dev/zero of=small/filler bs=1k count=400 2>/dev/null
  EXPECT_RC=1 expect_error "No space left on device" "$B" run $RUN -o r.csv --trajectory small/t.csv
  [ "$(cat small/t.csv)" = keep ] || fail "small/t.csv was changed"
  EXPECT_RC=1 expect_error "No space left on device" "$B" sweep "$DATA/small_sweep.xml" \
    -o small/s.csv -q
  [ "$(cat small/s.csv)" = keep ] || fail "small/s.csv was changed"
  [ "$(ls -A small | sort | tr '\n' ' ')" = "filler s.csv t.csv " ] ||
    fail "left on the full disk: $(ls -A small)"
  umount small
  echo "ok: full disks give the reason and leave no partial output"
  ;;
two_sweeps)
  # the second sweep on the same -o refuses at once, naming the file and
  # the first one's pid; the first completes with every row once. The first
  # is stopped (SIGSTOP) while it holds the lock, so the second cannot miss
  # it; a second that waited for the lock would hang until `timeout` ends it.
  cat >long.xml <<EOF
<busca-scenario seed="5" trials="6">
  <param key="cells" value="20000"/><param key="transient" value="0"/>
  <param key="steps" value="2000"/>
  <sweep key="density" values="0.2 0.3"/>
</busca-scenario>
EOF
  "$B" sweep long.xml -o out.csv -j 1 -q 2>first.err &
  first=$!
  i=0
  while [ ! -s out.csv.partial ] && [ $i -lt 600 ]; do sleep 0.05; i=$((i + 1)); done
  kill -STOP $first
  [ -s out.csv.partial ] || fail "the first sweep wrote no out.csv.partial"
  EXPECT_RC=1 expect_error \
    "busca sweep: out.csv.partial is in use by process $first (another run on the same output); wait for it or choose another -o" \
    timeout 60 "$B" sweep long.xml -o out.csv -j 1 -q
  ln -s out.csv link.csv
  EXPECT_RC=1 expect_error "out.csv.partial is in use by process $first" \
    timeout 60 "$B" sweep long.xml -o link.csv -j 1 -q
  kill -CONT $first
  wait $first || fail "the first sweep failed: $(cat first.err)"
  [ "$(wc -l <out.csv)" -eq 13 ] || fail "out.csv has $(wc -l <out.csv) lines, want 13"
  [ -z "$(sort out.csv | uniq -d)" ] || fail "duplicated rows"
  [ "$(cut -d, -f4,5 out.csv | tr '\n' ' ')" = \
    "point,trial 0,0 0,1 0,2 0,3 0,4 0,5 1,0 1,1 1,2 1,3 1,4 1,5 " ] || fail "rows out of order"
  [ ! -e out.csv.partial ] || fail "out.csv.partial left"
  echo "ok: a second sweep on the same output refuses at once; the first completes"
  ;;
*)
  echo "unknown case '$case_name'" >&2
  exit 2
  ;;
esac
exit 0
