#!/usr/bin/env python3
"""Merges speed-vs-error tables (the `speed_vs_error.md` that `examples/speed_vs_error.rs` writes,
or the same table copied into a document) and prints the merged table with its Pareto fronts,
computed as the sweep computes them (lower cost and lower error are better).

    tools/pareto.py BASE.md [UPDATE.md[:COLUMNS]] ...

BASE gives the rows and their numbers; each UPDATE replaces, in the rows with the same
configuration label, the COLUMNS named (comma-separated: `cost`, `gaits`, `b`; all three if
none are named). Rows an update does not hold keep their values. A row whose cost several
updates give gets the median of their costs (single timings of the cheap rows drift by 20 %
from call to call: time them in a few calls and pass every one). A file may hold more than one
table: `FILE@N` reads the N-th with the sweep's header (default the first).

Use it when a sweep's configurations were measured in more than one call, e.g. the B sets of
some rows kept from an earlier call while the others were rerun and every cost re-timed.
"""

import statistics
import sys

HEADER = "| # | sweep | configuration | cost (s/s) |"
COLUMNS = {"cost": [3], "gaits": [4, 5, 6, 7], "b": [8, 9]}


def table(spec):
    """The sweep table `spec` (`PATH` or `PATH@N`) names: a list of rows, each a list of its
    cells."""
    path, _, nth = spec.partition("@")
    nth = int(nth) if nth else 1
    rows, inside, seen = [], False, 0
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith(HEADER):
                seen += 1
                inside = seen == nth
                continue
            if inside:
                if not line.startswith("|"):
                    break
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                if cells[0].startswith("---"):
                    continue
                rows.append(cells)
    if not rows:
        sys.exit(f"{spec}: no table number {nth} starting with {HEADER!r}")
    return rows


def number(cell):
    try:
        return float(cell)
    except ValueError:
        return None


def scores(row):
    """(cost, B error, forward-speed error, turning-rate error); None where not measured."""
    return (number(row[3]), number(row[8]), number(row[5]), number(row[7]))


def front(points):
    """Indices of the points no other point matches or beats in every coordinate (strictly in
    one), by increasing first coordinate."""
    def dominates(a, b):
        return all(x <= y for x, y in zip(a, b)) and any(x < y for x, y in zip(a, b))

    keep = [(i, p) for i, p in points if not any(j != i and dominates(q, p) for j, q in points)]
    return [i for i, p in sorted(keep, key=lambda ip: ip[1][0])]


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    rows = table(argv[1])
    by_label = {r[2]: r for r in rows}
    costs = {}
    for arg in argv[2:]:
        path, _, cols = arg.partition(":")
        names = cols.split(",") if cols else list(COLUMNS)
        for n in names:
            if n not in COLUMNS:
                sys.exit(f"{arg}: column {n!r}: expected cost, gaits or b")
        for u in table(path):
            r = by_label.get(u[2])
            if r is None:
                sys.exit(f"{path}: configuration {u[2]!r} is not in {argv[1]}")
            for n in names:
                for c in COLUMNS[n]:
                    r[c] = u[c]
            if "cost" in names and number(u[3]) is not None:
                costs.setdefault(u[2], []).append(number(u[3]))
            if u[10] != "ok":
                r[10] = u[10]
    for label, cs in costs.items():
        by_label[label][3] = f"{statistics.median(cs):.3f}"
    print(HEADER + " forward speed (m/s) | error | turning rate (rad/s) | error | B endpoint error (m) | B runs | status |")
    print("|---" * 11 + "|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    sc = [scores(r) for r in rows]
    fronts = {
        "B endpoint error": [(i, (s[0], s[1])) for i, s in enumerate(sc) if s[0] is not None and s[1] is not None],
        "forward-speed error": [(i, (s[0], s[2])) for i, s in enumerate(sc) if s[0] is not None and s[2] is not None],
        "all three errors at once, rows with B runs": [
            (i, s) for i, s in enumerate(sc) if all(x is not None for x in s)
        ],
    }
    print()
    for name, pts in fronts.items():
        print(f"Pareto front (cost against {name}): rows {', '.join(rows[i][0] for i in front(pts))}.")


if __name__ == "__main__":
    main(sys.argv)
