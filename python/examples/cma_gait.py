"""Evolve the triangle's gait with pycma's ask/tell loop over ``shoal.evaluate``.

CMA-ES searches the unit box of the six gait genes (frequency, stroke asymmetry, two amplitudes,
two phases; gene = lo + u (hi - lo)); each generation is one ``shoal.evaluate`` call on the
Rust pool. pycma minimises, so the objective is ``-fitness`` (``shoal.adapters.cma_objective``).
Writes ``OUT/generations.csv``, ``OUT/fitness.png`` and ``OUT/best.ron`` (a scenario of the
best gait, runnable with ``shoal run``).

    python python/examples/cma_gait.py --generations 12 --population 8 --duration 3 --out out/cma_gait

The default environment is the particle cloud (``evaluate``'s default reduced environment);
``--environment "Drag(density: 1.0)"`` is a particle-free stand-in, many times faster.
"""

import argparse
import pathlib
import sys
from typing import List, Optional

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np
import cma

import shoal
from shoal.adapters import cma_objective, from_unit


def spec_for(environment: Optional[str], duration: float, seed: int) -> shoal.EvaluationSpec:
    env = f"environment: {environment}," if environment else ""
    return shoal.EvaluationSpec.from_ron(
        f"""(
    encoding: Gait(),
    {env}
    starts: List([(center: (0.0, 0.0), heading: 0.0)]),
    duration: {duration!r},
    fitness: Speed,
    seed: {seed},
)"""
    )


def main(argv: Optional[List[str]] = None) -> List[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=12)
    ap.add_argument("--population", type=int, default=8)
    ap.add_argument("--duration", type=float, default=3.0, help="simulated s per evaluation")
    ap.add_argument("--sigma", type=float, default=0.25, help="initial step size (unit box)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--environment", default=None, help="RON, e.g. 'Drag(density: 1.0)'")
    ap.add_argument("--out", default="out/cma_gait")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    spec = spec_for(args.environment, args.duration, args.seed)
    objective = cma_objective(spec, threads=args.threads, unit=True)
    es = cma.CMAEvolutionStrategy(
        np.full(spec.genome_length, 0.5),
        args.sigma,
        {"bounds": [0.0, 1.0], "popsize": args.population, "seed": args.seed, "verbose": -9},
    )
    rows, best_u, best_f = [], None, -np.inf
    for g in range(args.generations):
        x = es.ask()
        values = objective(x)  # -fitness, one Rust call for the generation
        es.tell(x, values)
        fitness = -np.asarray(values)
        i = int(np.argmax(fitness))
        if fitness[i] > best_f:
            best_f, best_u = float(fitness[i]), np.asarray(x[i])
        rows.append(
            dict(generation=g, best=float(fitness.max()), mean=float(fitness.mean()),
                 worst=float(fitness.min()), best_so_far=best_f)
        )
        print(f"generation {g:3d}: best {fitness.max():.4f} m/s, mean {fitness.mean():.4f} m/s")

    with open(out / "generations.csv", "w") as f:
        f.write("generation,best,mean,worst,best_so_far\n")
        for r in rows:
            f.write(f"{r['generation']},{r['best']},{r['mean']},{r['worst']},{r['best_so_far']}\n")
    genes = from_unit(spec, best_u)
    (out / "best.ron").write_text(spec.decode(genes))
    print("best gait:", {n: round(float(v), 4) for n, v in zip(spec.gene_names, genes)}, f"{best_f:.4f} m/s")

    fig, ax = plt.subplots(figsize=(6, 4))
    gens = [r["generation"] for r in rows]
    ax.plot(gens, [r["best"] for r in rows], label="best")
    ax.plot(gens, [r["mean"] for r in rows], label="mean")
    ax.plot(gens, [r["best_so_far"] for r in rows], "k--", label="best so far")
    ax.set_xlabel("generation")
    ax.set_ylabel("speed (m/s)")
    ax.set_title(f"CMA-ES over the triangle's gait ({spec.duration:g} s evaluations)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "fitness.png", dpi=100)
    print("wrote", out / "fitness.png", out / "generations.csv", out / "best.ron")
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
