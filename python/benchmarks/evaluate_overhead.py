"""The cost of the Python boundary: ``shoal.evaluate`` against Rust's ``evaluate_batch`` alone.

Paired rounds in one process on the same thread pool, alternating which goes first: each
round times ``shoal.evaluate`` from Python (array conversion, GIL release, the batch, results
as numpy arrays and the JSON records) and ``evaluate_batch`` timed inside Rust around the same
call. Prints the median of the per-round ratios (paired, so a noisy shared machine moves both
halves of a round together).

    python python/benchmarks/evaluate_overhead.py --population 64 --rounds 7
"""

import argparse
import statistics
import time

import numpy as np

import shoal
from shoal import _shoal

SPECS = {
    "cloud": """(encoding: Gait(), starts: List([(center: (0.0, 0.0), heading: 0.0)]),
                 duration: {d}, fitness: Speed, seed: 1)""",
    "drag": """(encoding: Gait(), environment: Drag(density: 1.0),
                starts: List([(center: (0.0, 0.0), heading: 0.0)]),
                duration: {d}, fitness: Speed, seed: 1)""",
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--population", type=int, default=64)
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--environment", choices=sorted(SPECS), default="cloud")
    ap.add_argument("--duration", type=float, default=0.2, help="simulated s per evaluation")
    ap.add_argument("--threads", type=int, default=None)
    args = ap.parse_args()
    spec = shoal.EvaluationSpec.from_ron(SPECS[args.environment].format(d=repr(args.duration)))
    rng = np.random.default_rng(0)
    g = rng.uniform(spec.lower, spec.upper, size=(args.population, spec.genome_length))
    shoal.evaluate(g[:2], spec, threads=args.threads)  # start the pool

    def python_side() -> float:
        t = time.perf_counter()
        shoal.evaluate(g, spec, threads=args.threads)
        return time.perf_counter() - t

    def rust_side() -> float:
        return _shoal.rust_batch_seconds(g.tobytes(), *g.shape, spec, args.threads)

    ratios, py_s, rs_s = [], [], []
    for r in range(args.rounds):
        if r % 2 == 0:
            p, q = python_side(), rust_side()
        else:
            q, p = rust_side(), python_side()
        ratios.append(p / q)
        py_s.append(p)
        rs_s.append(q)
        print(f"round {r}: shoal.evaluate {p:.4f} s, evaluate_batch {q:.4f} s, ratio {p / q:.4f}")
    # The boundary's own cost, free of the batch's noise: the same call for genomes that fail at
    # once (one gene short), so nearly all of its time is conversion, hand-off and results.
    short = np.ascontiguousarray(g[:, :-1])
    fixed = []
    for _ in range(51):
        t = time.perf_counter()
        shoal.evaluate(short, spec, threads=args.threads)
        fixed.append(time.perf_counter() - t)
    m = statistics.median(ratios)
    f = statistics.median(fixed)
    print(f"boundary cost for {args.population} genomes (failing at once, median of 51): "
          f"{1e3 * f:.3f} ms = {100 * f / statistics.median(rs_s):.3f} % of the median batch")
    print(
        f"{args.population} genomes x {spec.duration} s in {args.environment}: median "
        f"shoal.evaluate {statistics.median(py_s):.4f} s, evaluate_batch "
        f"{statistics.median(rs_s):.4f} s; median paired overhead {100 * (m - 1):+.2f} % "
        f"(min {100 * (min(ratios) - 1):+.2f} %, max {100 * (max(ratios) - 1):+.2f} %)"
    )


if __name__ == "__main__":
    main()
