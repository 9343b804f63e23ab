# lib.sh - what busca's shell tests share. Sourced by a test script after it
# sets B (the busca executable) and SRC (the source tree); makes and enters a
# fresh work directory (removed on exit) and defines the checks below. A
# check that fails prints "FAIL: ..." on stderr and exits 1.

WORK=$(mktemp -d "${TMPDIR:-/tmp}/busca-test.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 2

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# expect_error NEEDLE CMD...: a failing exit (exactly $EXPECT_RC when that is
# set), exactly one line on stderr containing NEEDLE, nothing on stdout.
expect_error() {
  needle=$1
  shift
  "$@" >out.txt 2>err.txt
  rc=$?
  [ "$rc" -ne 0 ] || fail "'$*' succeeded"
  [ -z "${EXPECT_RC:-}" ] || [ "$rc" -eq "$EXPECT_RC" ] || fail "'$*' exited $rc, expected $EXPECT_RC"
  lines=$(wc -l <err.txt)
  [ "$lines" -eq 1 ] || fail "'$*' wrote $lines stderr lines: $(cat err.txt)"
  grep -qF -- "$needle" err.txt || fail "'$*': '$(cat err.txt)' lacks '$needle'"
  [ ! -s out.txt ] || fail "'$*' wrote to stdout: $(head -c 200 out.txt)"
  echo "ok: $* -> $(cat err.txt)"
}

# column FILE NAME ROW: value of column NAME in data row ROW (1-based).
column() {
  awk -F, -v name="$2" -v row="$3" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next }
    NR == row + 1 { print $c }' "$1"
}

# near NAME A B TOL: |A - B| <= TOL, or fail.
near() {
  awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && b != "" && d <= t) }' ||
    fail "$1: $2 vs $3 (tolerance $4)"
  echo "ok: $1 $2 ~ $3 (tolerance $4)"
}

# same_table GOT WANT [TOL]: same header and lines, text fields equal,
# numbers equal to TOL relative (default 1e-12), empty fields empty in both.
same_table() {
  awk -F, -v tol="${3:-1e-12}" 'NR == FNR { want[FNR] = $0; nw = FNR; next }
    { ng = FNR
      if (FNR == 1) { if ($0 != want[1]) { print "header " $0 " / " want[1]; bad = 1 }; next }
      n = split(want[FNR], w, ","); m = split($0, g, ",")
      if (n != m) { print "line " FNR ": " m " fields, want " n; bad = 1; next }
      for (i = 1; i <= n; i++) {
        if (w[i] == g[i]) continue
        if (w[i] != "" && g[i] != "" && w[i] ~ /^-?[0-9.eE+-]+$/ && g[i] ~ /^-?[0-9.eE+-]+$/) {
          d = w[i] - g[i]; if (d < 0) d = -d; s = w[i] < 0 ? -w[i] : w[i]
          if (d <= tol * (s > 1 ? s : 1)) continue
        }
        print "line " FNR " field " i ": got " g[i] ", want " w[i]; bad = 1
      } }
    END { if (ng != nw) { print ng " lines, want " nw; bad = 1 }; exit bad }' "$2" "$1" ||
    fail "$1 differs from $2"
}

# is_figure FORMAT FILE: FILE starts as an svg, pdf or png file does, or fail.
is_figure() {
  case $1 in
  svg) head -c 300 "$2" | grep -q "<svg" ;;
  pdf) [ "$(head -c 5 "$2")" = "%PDF-" ] ;;
  png) [ "$(od -An -tx1 -N8 "$2" | tr -d ' \n')" = 89504e470d0a1a0a ] ;;
  *) false ;;
  esac || fail "$2 is not a $1 file"
}

# png_size FILE: "WIDTH HEIGHT" of a PNG, from its IHDR chunk.
png_size() {
  od -An -tu1 -j16 -N8 "$1" |
    awk '{ printf "%d %d\n", (($1 * 256 + $2) * 256 + $3) * 256 + $4, (($5 * 256 + $6) * 256 + $7) * 256 + $8 }'
}
