#!/usr/bin/env python3
"""table.py - the per-stop table and the row summary of scenarios/adlershof/README.md.

    python3 table.py stops-60.csv stops-240.csv rows-60.csv rows-240.csv

Reads the per-stop tables (`busca sumo --stops`) and result rows of the two
arrival rates and prints, per stop, the means over the trials (± standard
error of the mean where the README gives one), then the means of the rows.
Standard library only.
"""
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x != "" else math.nan


def mean_se(values):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return math.nan, math.nan
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, math.nan
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, sd / math.sqrt(len(v))


def by_stop(rows):
    out = {}
    for r in rows:
        out.setdefault(r["stop"], []).append(r)
    return out


def pm(values, digits):
    m, se = mean_se(values)
    return f"{m:.{digits}f} ± {se:.{digits}f}"


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    low, high = by_stop(read(argv[1])), by_stop(read(argv[2]))
    print("| stop | line, seq | 60/h: boarded | headway mean | headway CV | wait mean "
          "| dwell mean | 240/h: boarded | headway CV | wait mean | dwell mean |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for stop, rs in low.items():
        hs = high[stop]
        col = lambda rows, k: [num(r[k]) for r in rows]  # noqa: E731
        print(f"| `{stop}` | {rs[0]['line']}, {rs[0]['seq']} "
              f"| {mean_se(col(rs, 'boarded'))[0]:.0f} "
              f"| {mean_se(col(rs, 'headway_mean'))[0]:.1f} "
              f"| {pm(col(rs, 'headway_cv'), 3)} | {pm(col(rs, 'wait_mean'), 1)} "
              f"| {pm(col(rs, 'dwell_mean'), 1)} "
              f"| {mean_se(col(hs, 'boarded'))[0]:.0f} "
              f"| {pm(col(hs, 'headway_cv'), 3)} | {pm(col(hs, 'wait_mean'), 1)} "
              f"| {pm(col(hs, 'dwell_mean'), 1)} |")
    keys = ["vehicles", "buses", "buses_departed", "buses_arrived", "teleports", "boarded",
            "wait_mean", "speed_bus", "speed_car", "dwell_mean", "passed", "still_waiting"]
    for path in argv[3:]:
        rows = read(path)
        parts = []
        for k in keys:
            v = [num(r[k]) for r in rows]
            parts.append(f"{k} {mean_se(v)[0]:.4g} [{min(v):.4g}, {max(v):.4g}]")
        print(f"{path} ({len(rows)} trials): " + "; ".join(parts))


if __name__ == "__main__":
    main(sys.argv)
