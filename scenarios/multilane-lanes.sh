#!/bin/sh
# Per-lane occupancy and speeds on two lanes (REPRODUCTION.md, fig:fd_multi_alpha):
# how many buses and cars sit in lane 1 (the bus lane) and in lane 2, and how fast
# each lane moves, from busca run's --trajectory of the last 1000 steps of
# 3000 + 3000 (L = 500, p_l = 1), one realisation per seed 1..SEEDS, averaged.
#
#   sh scenarios/multilane-lanes.sh OUT FB "ALPHAS" "RHOS" SEEDS [busca run flags...]
#   e.g. sh scenarios/multilane-lanes.sh lanes.csv 0.5 "0.1 0.01" "0.2 0.4 0.6" 4
#
# OUT columns: alpha, rho (requested), bus_fraction, dens1_bus, dens1_car, dens1,
# dens2 (vehicles per cell of that lane), v_bus1, v_car1, v_lane1, v_lane2 (cells
# moved per step, mean over the vehicles of the lane) and v1_over_v2. Extra flags
# (e.g. --update sequential) go to every run. Runs at nice 19; BUSCA as in claims.sh.
set -eu
[ $# -ge 5 ] || { echo "usage: sh scenarios/multilane-lanes.sh OUT FB \"ALPHAS\" \"RHOS\" SEEDS [busca run flags...]" >&2; exit 2; }
out=$1; fb=$2; alphas=$3; rhos=$4; ns=$5; shift 5
B=${BUSCA:-./build/src/cli/busca}
L=500; W=1000
d=$(mktemp -d); trap 'rm -rf "$d"' EXIT
echo "alpha,rho,bus_fraction,dens1_bus,dens1_car,dens1,dens2,v_bus1,v_car1,v_lane1,v_lane2,v1_over_v2" >"$d/out.csv"
for a in $alphas; do for rho in $rhos; do
  for s in $(seq 1 "$ns"); do
    nice -n 19 "$B" run --lanes 2 --cells $L --density "$rho" --alpha "$a" --bus-fraction "$fb" --p-lane 1 \
      --transient 3000 --steps 3000 --seed "$s" --from 5001 --to 6000 --trajectory "$d/tr.csv" -o "$d/r.csv" "$@"
    sed 1d "$d/tr.csv"
  done | awk -F, -v L=$L -v rho="$rho" -v a="$a" -v fb="$fb" -v T=$((W * ns)) '
    { k = $3 $4; n[k]++; v[k] += $6 }
    END { n1 = n["bus1"] + n["car1"]; v1 = v["bus1"] + v["car1"]
      printf "%s,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", a, rho, fb, n["bus1"]/T/L, n["car1"]/T/L, n1/T/L, n["car2"]/T/L,
        (n["bus1"] ? v["bus1"]/n["bus1"] : 0), (n["car1"] ? v["car1"]/n["car1"] : 0), (n1 ? v1/n1 : 0),
        (n["car2"] ? v["car2"]/n["car2"] : 0), (n1 && v["car2"] ? (v1/n1)/(v["car2"]/n["car2"]) : 0) }' >>"$d/out.csv"
done; done
mv "$d/out.csv" "$out"
