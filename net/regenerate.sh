#!/bin/sh
# Regenerates the checked-in SUMO ring networks with `busca net`.
# Usage: net/regenerate.sh [path/to/busca]   (default: $BUSCA, then
# build/src/cli/busca, then busca on PATH). Needs SUMO's netconvert.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
busca=${1:-${BUSCA:-}}
if [ -z "$busca" ]; then
  if [ -x "$here/../build/src/cli/busca" ]; then
    busca="$here/../build/src/cli/busca"
  else
    busca=busca
  fi
fi
# Relative output names keep absolute paths out of netconvert's header comment.
cd "$here"
for cells in 500 5120; do
  for lanes in 1 2; do
    "$busca" net --cells "$cells" --lanes "$lanes" -o "ring${cells}_${lanes}.net.xml"
    echo "wrote net/ring${cells}_${lanes}.net.xml"
  done
done
