#!/bin/sh
# install_test.sh CASE BUILD_DIR SOURCE_DIR - the installed tool:
#   tree: cmake --install into a private prefix, then a tiny C program
#         compiled and linked against it with pkg-config runs the CA, and the
#         installed busca and its man page work;
#   deb:  cpack -G DEB into a private directory; the package's control
#         fields (Depends) and contents (skipped, 77, without dpkg-deb).
# Everything is written inside the test's own temporary directory.
set -u
case_name=$1
BUILD=$2
SRC=$3
B=$BUILD/src/cli/busca
. "$SRC/tests/cli/lib.sh"

case $case_name in
tree)
  P=$WORK/prefix
  cmake --install "$BUILD" --prefix "$P" >install.log 2>&1 || fail "cmake --install: $(tail -3 install.log)"
  [ -x "$P/bin/busca" ] || fail "no bin/busca"
  for sibling in busca-sumo busca-gui; do
    if [ -x "$BUILD/src/cli/$sibling" ]; then
      [ -x "$P/bin/$sibling" ] || fail "$sibling built but not installed"
    fi
  done
  for f in lib/libbusca_core.a lib/libbusca_measure.a lib/libbusca_scenario.a lib/libbusca_io.a \
    include/busca/busca_run.h include/busca/busca_params.h include/busca/busca_road.h \
    include/busca/busca_csv.h include/busca/busca_number.h lib/pkgconfig/busca.pc \
    share/man/man1/busca.1 share/doc/busca/README.md; do
    [ -s "$P/$f" ] || fail "not installed: $f"
  done
  ! ls "$P/include/busca/" | grep -q internal || fail "internal headers installed"
  "$P/bin/busca" run --steps 100 --transient 100 >r.csv || fail "installed busca run"
  [ "$(wc -l <r.csv)" -eq 2 ] || fail "installed busca: no row"
  "$P/bin/busca" >h.txt || fail "installed busca alone"
  grep -q "^commands:" h.txt || fail "installed busca help"
  # the man page: generated from --help, one section per command, readable by man
  grep -q '^\.TH BUSCA 1' "$P/share/man/man1/busca.1" || fail "man page header"
  for c in RUN SWEEP BENCH PLOT ANALYZE FCD; do
    grep -q "^\.SH BUSCA $c\$" "$P/share/man/man1/busca.1" || fail "man page lacks busca ${c}"
  done
  if command -v man >/dev/null 2>&1; then
    MANWIDTH=80 man -l "$P/share/man/man1/busca.1" 2>/dev/null | grep -q "did you mean\|--summary" ||
      fail "man -l does not render busca.1"
  fi
  # embedding: a C program against the installed tree only
  cat >embed.c <<'C'
#include <stdio.h>
#include <busca_number.h>
#include <busca_run.h>
int main(void) {
  busca_params p = busca_params_default();
  busca_diag d;
  double alpha;
  if (!busca_number_parse("10^-2", &alpha)) return 3;
  p.road.alpha = alpha;
  p.transient = 200;
  p.steps = 200;
  if (busca_params_resolve(&p, &d) != BUSCA_OK) { fprintf(stderr, "%s\n", d.message); return 4; }
  busca_observables o;
  if (busca_run_realisation(&p, 0, NULL, NULL, 0, &o, &d) != BUSCA_OK) {
    fprintf(stderr, "%s\n", d.message);
    return 5;
  }
  printf("vehicles %lld speed %.6f\n", (long long)o.vehicles, o.speed);
  return 0;
}
C
  PKG_CONFIG_PATH=$P/lib/pkgconfig
  export PKG_CONFIG_PATH
  flags=$(pkg-config --cflags --libs busca) || fail "pkg-config busca"
  echo "pkg-config --cflags --libs busca: $flags"
  # shellcheck disable=SC2086
  cc -std=c11 -o embed embed.c $flags || fail "compile and link against the installed tree"
  ./embed >embed.txt || fail "the embedding program failed"
  grep -q "^vehicles 100 speed " embed.txt || fail "embedding output: $(cat embed.txt)"
  # the same realisation as the installed busca's
  "$P/bin/busca" run --alpha 0.01 --steps 200 --transient 200 >e.csv || fail "busca run"
  want=$(column e.csv speed 1)
  got=$(awk '{ print $4 }' embed.txt)
  near "embedded speed" "$got" "$want" 1e-6
  echo "ok: installed tree: busca, headers, static libraries, busca.pc, busca(1)"
  ;;
deb)
  command -v dpkg-deb >/dev/null 2>&1 || exit 77
  cpack -G DEB --config "$BUILD/CPackConfig.cmake" -B "$WORK/pkg" >cpack.log 2>&1 ||
    fail "cpack -G DEB: $(tail -5 cpack.log)"
  deb=$(ls "$WORK"/pkg/busca_*.deb 2>/dev/null | head -1)
  [ -n "$deb" ] || fail "no busca_*.deb: $(ls "$WORK/pkg")"
  dpkg-deb -f "$deb" Package Version Architecture Depends >control.txt || fail "dpkg-deb -f"
  cat control.txt
  grep -q "^Package: busca$" control.txt || fail "package name"
  for dep in libxml2 libpng16-16 libcairo2 libc6; do
    grep "^Depends:" control.txt | grep -q "$dep" || fail "Depends lacks $dep"
  done
  if [ -x "$BUILD/src/cli/busca-gui" ]; then
    grep "^Depends:" control.txt | grep -q "sumo" || fail "Depends lacks sumo (libsumocpp)"
  fi
  dpkg-deb -c "$deb" >contents.txt || fail "dpkg-deb -c"
  files="./usr/bin/busca"
  [ ! -x "$BUILD/src/cli/busca-sumo" ] || files="$files ./usr/bin/busca-sumo"
  for f in $files ./usr/lib/pkgconfig/busca.pc ./usr/include/busca/busca_run.h \
    ./usr/share/man/man1/busca.1; do
    grep -q " $f\$" contents.txt || fail "the package lacks $f"
  done
  # every shared library busca needs is a declared dependency's (dpkg -S)
  if command -v dpkg >/dev/null 2>&1 && command -v ldd >/dev/null 2>&1; then
    deps=$(sed -n 's/^Depends: //p' control.txt | tr ',' '\n' | sed 's/(.*//; s/ //g')
    for lib in libxml2.so.2 libpng16.so.16 libcairo.so.2 libsumocpp.so libtracicpp.so; do
      path=$(ldd "$B" "$BUILD/src/cli/busca-sumo" "$BUILD/src/cli/busca-gui" 2>/dev/null |
        awk -v l="$lib" '$1 == l { print $3; exit }')
      [ -n "$path" ] || continue
      pkg=$(dpkg -S "$path" 2>/dev/null | head -1 | cut -d: -f1)
      [ -n "$pkg" ] || pkg=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | head -1 | cut -d: -f1)
      [ -z "$pkg" ] || echo "$deps" | grep -qx "$pkg" || fail "$lib is in package $pkg, not declared"
      echo "ok: $lib from $pkg, declared"
    done
  fi
  echo "ok: $(basename "$deb"): control fields and contents"
  ;;
*)
  fail "no such case: $case_name"
  ;;
esac
exit 0
