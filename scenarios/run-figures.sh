#!/bin/sh
# Runs the paper's figure scenarios at full scale (50 trials, the files' grids) into
# OUTDIR, one CSV per file and window, and logs the time of each run to OUTDIR/times.tsv.
#
#   sh scenarios/run-figures.sh OUTDIR [WINDOW] [FILE...]
#
# WINDOW: paper   - the files as they are: Table 1's T_tau = 3000, T = 3000 (fig-capacity:
#                   3000 + 9000); CSV OUTDIR/NAME.csv
#         authors - the window of the authors' own data: T_tau = 1000, T = 3000 (the
#                   scenario's transient 3000 replaced by 1000, nothing else changed;
#                   fig-capacity keeps its 9000 measured steps); CSV OUTDIR/NAME-authors.csv
#         both    - (default) paper, then authors
# FILE...: scenario files (default: every scenarios/fig-*.xml). Files whose transient is
# not 3000 (e.g. full-bus.xml) run as they are under either window name.
#
# Environment: BUSCA (default ./build/src/cli/busca), THREADS (default 1), NICE (default
# 10). An interrupted run resumes from OUTDIR/NAME.csv.partial when started again; a CSV
# that exists already is not run again (delete it to rerun).
# scenarios/claims.sh reads the CSVs this writes.
set -eu
[ $# -ge 1 ] || { echo "usage: sh scenarios/run-figures.sh OUTDIR [paper|authors|both] [FILE...]" >&2; exit 2; }
out=$1; shift
window=both
case ${1-} in paper|authors|both) window=$1; shift ;; esac
here=$(dirname "$0")
[ $# -gt 0 ] || set -- "$here"/fig-*.xml
B=${BUSCA:-./build/src/cli/busca}
T=${THREADS:-1}
N=${NICE:-10}
mkdir -p "$out/xml"
[ -f "$out/times.tsv" ] || printf 'csv\twindow\trealisations\tvehicle_updates\twall_s\tuser_s\tthreads\tstarted_utc\n' >"$out/times.tsv"

run_one() { # $1 scenario file, $2 window
  name=$(basename "$1" .xml)
  if [ "$2" = authors ]; then
    csv=$out/$name-authors.csv
    xml=$out/xml/$name-authors.xml
    sed -e 's|<param key="transient" value="3000"/>|<param key="transient" value="1000"/>|' "$1" >"$xml"
  else
    csv=$out/$name.csv
    xml=$1
  fi
  [ -f "$csv" ] && { echo "$csv exists, skipped" >&2; return 0; }
  size=$("$B" sweep "$xml" --dry-run 2>&1 | sed -n 's/.* = \([0-9]*\) realisations, \([0-9.e+]*\) vehicle-updates.*/\1\t\2/p')
  start=$(date -u +%Y-%m-%dT%H:%M:%SZ)
  /usr/bin/time -f '%e\t%U' -o "$csv.time" nice -n "$N" "$B" sweep "$xml" --threads "$T" --quiet -o "$csv"
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$(basename "$csv")" "$2" "$size" "$(cat "$csv.time")" "$T" "$start" >>"$out/times.tsv"
  echo "$csv: $(cat "$csv.time") s wall/user" >&2
}

for f in "$@"; do
  case $window in
    paper) run_one "$f" paper ;;
    authors) run_one "$f" authors ;;
    both) run_one "$f" paper; run_one "$f" authors ;;
  esac
done
