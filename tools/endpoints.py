#!/usr/bin/env python3
"""Swimmer B's endpoints in two `shoal run` sets of the same scenario starts, compared.

    tools/endpoints.py SET_A SET_B [--runs N] [--within 1.5]

For the runs both sets finished (the first N if given), prints each set's count that came
within `--within` metres of the source at some time and at the end, its median and largest
final distance to the source, and the distance between the final centres of the same start in
the two sets: mean, median, largest (the endpoint error when one set is the reference; the
chaos floor when the two differ only by float rounding). Reads each set's `run_NNN.json`.
"""

import argparse
import glob
import json
import math
import os
import statistics
import sys


def runs(folder):
    out = {}
    for path in glob.glob(os.path.join(folder, "run_*.json")):
        with open(path, encoding="utf-8") as f:
            r = json.load(f)
        out[r["index"]] = r
    if not out:
        sys.exit(f"{folder}: no run_NNN.json")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--runs", type=int, default=None, help="only the first N starts")
    ap.add_argument("--within", type=float, default=1.5, help="reach radius, m")
    args = ap.parse_args()
    a, b = runs(args.a), runs(args.b)
    both = sorted(set(a) & set(b))
    if args.runs is not None:
        both = [i for i in both if i < args.runs]
    if not both:
        sys.exit("no start finished in both sets")
    for i in both:
        sa, sb = a[i]["start"], b[i]["start"]
        if math.dist(sa["center"], sb["center"]) > 1e-4 or abs(sa["heading"] - sb["heading"]) > 1e-4:
            sys.exit(f"run {i}: the two sets start it differently")
    print(f"{len(both)} starts in both sets")
    for name, folder, s in (("A", args.a, a), ("B", args.b, b)):
        fin = [s[i]["summary"]["final_distance_to_source"] for i in both]
        near = sum(s[i]["summary"]["min_distance_to_source"] <= args.within for i in both)
        end = sum(d <= args.within for d in fin)
        print(
            f"set {name} ({os.path.basename(os.path.normpath(folder))}): "
            f"within {args.within} m {near}/{len(both)}, at the end {end}/{len(both)}, "
            f"final distance median {statistics.median(fin):.2f} m, largest {max(fin):.2f} m"
        )
    d = [math.dist(a[i]["summary"]["final_center"], b[i]["summary"]["final_center"]) for i in both]
    print(
        f"endpoint distance: mean {statistics.mean(d):.2f} m, median {statistics.median(d):.2f} m, "
        f"largest {max(d):.2f} m (start {both[d.index(max(d))]})"
    )


if __name__ == "__main__":
    main()
