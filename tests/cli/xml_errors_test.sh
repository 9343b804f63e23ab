#!/bin/sh
# xml_errors_test.sh CASE BUSCA SOURCE_DIR - every libxml2 message reaches
# the user as busca's one-line diagnostic: scenario and FCD files in broken
# encodings (the fuzz corpora's enc_*.xml: ISO-2022-JP with invalid bytes,
# a wrong UTF-16 label, an unknown encoding, cut Shift_JIS, invalid EUC-JP,
# an odd UTF-16 file) give exactly one stderr line and a failing exit.
set -u
case_name=$1
B=$2
SRC=$3
CORPUS=$SRC/tests/fuzz/corpus
. "$SRC/tests/cli/lib.sh"

case $case_name in
scenario)
  n=0
  for f in "$CORPUS"/scenario/enc_*.xml; do
    expect_error "$f" "$B" run "$f"
    expect_error "malformed XML" "$B" sweep "$f" -o s.csv
    [ ! -e s.csv ] && [ ! -e s.csv.partial ] || fail "a failed sweep left output"
    n=$((n + 1))
  done
  [ $n -ge 6 ] || fail "only $n broken-encoding scenarios"
  expect_error "input conversion failed" "$B" run "$CORPUS/scenario/enc_iso2022jp_invalid.xml"
  echo "ok: $n scenario files in broken encodings give one line each"
  ;;
fcd)
  n=0
  for f in "$CORPUS"/fcd/enc_*.xml; do
    expect_error "$f" "$B" fcd "$f" --cells 100 --lanes 1
    n=$((n + 1))
  done
  [ $n -ge 4 ] || fail "only $n broken-encoding FCD files"
  expect_error "input conversion failed" "$B" fcd "$CORPUS/fcd/enc_iso2022jp_invalid.xml" \
    --cells 100 --lanes 1
  echo "ok: $n FCD files in broken encodings give one line each"
  ;;
*)
  echo "unknown case '$case_name'" >&2
  exit 2
  ;;
esac
exit 0
