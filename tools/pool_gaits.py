#!/usr/bin/env python3
"""Pools the runs of several `gait_ensemble` results.csv files (different seeds) and prints, per
gait and environment, the mean and standard deviation of the speed along the heading and of the
turning rate, and the gap to the first environment's mean with its standard error, computed as
`gait_ensemble` computes them for one set (unpaired: sd^2/n of both, relative to the reference's
mean, signed by the reference's direction).

    tools/pool_gaits.py out/gait_ensemble_seed2/results.csv out/gait_ensemble_seed3/results.csv ...

Environments are told apart by their definition (the same one may be named differently in two
sets; each is shown with every name it had). Only runs with status `ok` count. The first
environment met in the first file is the reference.
"""
import csv
import math
import sys
from collections import OrderedDict


def mean_sd(xs):
    n = len(xs)
    m = sum(xs) / n
    var = sum((x - m) ** 2 for x in xs) / max(n - 1, 1)
    return m, math.sqrt(var)


def main(paths):
    if not paths:
        sys.exit(__doc__)
    runs = OrderedDict()  # (gait, definition) -> list of (speed, turn)
    envs, gaits, names = [], [], {}
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                if row["status"] != "ok":
                    continue
                g, e = row["gait"], row["definition"]
                if e not in envs:
                    envs.append(e)
                    names[e] = []
                if row["environment"] not in names[e]:
                    names[e].append(row["environment"])
                if g not in gaits:
                    gaits.append(g)
                runs.setdefault((g, e), []).append(
                    (float(row["speed"]), float(row["turning_rate"]))
                )
    label = {e: "/".join(names[e]) for e in envs}
    print(f"{len(paths)} sets pooled; gaps to {label[envs[0]]}'s mean ± their standard error\n")
    print("| gait | environment | runs | speed (m/s) | gap | turning rate (rad/s) | gap |")
    print("|---|---|---|---|---|---|---|")
    for g in gaits:
        ref = runs.get((g, envs[0]))
        for e in envs:
            rows = runs.get((g, e))
            if not rows:
                continue
            cells = []
            for i in (0, 1):
                m, sd = mean_sd([r[i] for r in rows])
                if e == envs[0] or not ref:
                    gap = "—"
                else:
                    rm, rsd = mean_sd([r[i] for r in ref])
                    se = math.sqrt(sd * sd / len(rows) + rsd * rsd / len(ref)) / abs(rm)
                    gap = f"{100 * (m - rm) / rm:+.1f} ± {100 * se:.1f} %"
                cells += [f"{m:.3f} ± {sd:.3f}", gap]
            print(f"| {g} | {label[e]} | {len(rows)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
