# sumo_cli_lib.sh - what the `busca sumo` shell tests share (cosim_cli.sh,
# netsim_cli.sh). Sourced after setting B (busca) and W (the case's work
# directory, made afresh here, also TMPDIR). A failed check prints
# "FAIL: ..." and counts; the script ends with [ "$fails" -eq 0 ].
rm -rf "$W" && mkdir -p "$W" || exit 1
export TMPDIR="$W" # busca's work and temporary directories stay in the case's directory
export XDG_CACHE_HOME="$W/cache" # and so does busca sumo's network cache
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

# expect_error EXIT WORD ARGS...: `busca sumo ARGS` exits with EXIT and
# writes one stderr line holding WORD (a grep pattern)
expect_error() {
  want=$1 word=$2
  shift 2
  "$B" sumo "$@" >"$W/out" 2>"$W/err"
  rc=$?
  [ "$rc" = "$want" ] || fail "busca sumo $*: exit $rc, wanted $want ($(cat "$W/err"))"
  grep -q -- "$word" "$W/err" || fail "busca sumo $*: no '$word' in: $(cat "$W/err")"
  [ "$(wc -l <"$W/err")" -eq 1 ] || fail "busca sumo $*: not one line: $(cat "$W/err")"
}
