#!/bin/sh
# One MODEL.md choice or run condition changed at a time, on two lanes (REPRODUCTION.md,
# fig:fd_multi_alpha's upper boundary): f_B = 0.5, p_l = 1, L = 500, 3000 + 3000 unless
# the variant says otherwise; alpha = 0.1 and 10^-2; rho = 0.36 ... 0.72; 6 trials
# (L = 2000: 3). Variants: base, transient20000 (also: the random start is forgotten),
# L2000, p_lane0.5, sequential (random-sequential update), window1000 (the authors'
# 1000 + 3000). OUT: busca run's rows with a first column `variant`.
#
#   sh scenarios/multilane-variants.sh OUT        (about 36 s of CPU, at nice 19)
set -eu
[ $# -eq 1 ] || { echo "usage: sh scenarios/multilane-variants.sh OUT" >&2; exit 2; }
out=$1
B=${BUSCA:-./build/src/cli/busca}
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
: >"$d/out.csv"
run() { tag=$1; tr=$2; shift 2
  for a in 0.1 0.01; do for r in 0.36 0.44 0.52 0.56 0.6 0.66 0.72; do
    nice -n 19 "$B" run --lanes 2 --bus-fraction 0.5 --p-lane 1 --cells 500 --transient 3000 --steps 3000 \
      --alpha $a --density $r --trials "$tr" "$@" -o - | sed "1s/^/variant,/; 2,\$s/^/$tag,/" >"$d/rows.csv"
    if [ -s "$d/out.csv" ]; then sed 1d "$d/rows.csv" >>"$d/out.csv"; else cat "$d/rows.csv" >"$d/out.csv"; fi
  done; done; }
run base 6
run transient20000 6 --transient 20000
run L2000 3 --cells 2000
run p_lane0.5 6 --p-lane 0.5
run sequential 6 --update sequential
run window1000 6 --transient 1000
mv "$d/out.csv" "$out"
