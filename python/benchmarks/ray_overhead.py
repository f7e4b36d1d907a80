"""Ray's overhead on shoal's evaluations, measured on this machine, and the scaling model of
``docs/distributed.md`` fitted to it.

    python python/benchmarks/ray_overhead.py [--rounds 5] [--population 24] [--duration 4.0]

Paired rounds, in turn: ``shoal.evaluate`` on 2 threads, a ``RayEvaluator`` with 1 actor of 2
CPUs, one with 2 actors of 1 CPU (local Ray on 127.0.0.1). Medians of the rounds are printed,
with the per-generation overhead of Ray measured on evaluations that cost almost nothing, the
optimiser's ask/tell for populations of 100 to 10,000, and the bytes crossing per evaluation.
"""

import argparse
import json
import math
import os
import pickle
import statistics
import time

os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")

import numpy as np  # noqa: E402

SPEC = """(
    encoding: Gait(amplitude: (0.0, 0.7)),
    environment: Drag(density: 1.0),
    starts: Random(count: 1, side: 16.0),
    duration: {duration},
    fitness: Forward,
    seed: 7,
)"""

CLOUD = """(
    encoding: Gait(amplitude: (0.0, 0.7)),
    starts: List([(center: (0.0, 0.0), heading: 0.3)]),
    duration: {duration},
    fitness: Forward,
    seed: 3,
)"""


def timed(f):
    t = time.perf_counter()
    r = f()
    return time.perf_counter() - t, r


def model(m, eval_s, cores_per_node=32):
    """Predicted efficiency (ideal time / predicted time) of one generation, from the measured
    figures ``m`` (this script's JSON): see docs/distributed.md for the terms."""
    # Fixed and per-chunk driver cost, from the near-free generations (Ray minus plain).
    t1 = m["tiny_generation"]["P8_1x2"]
    t2 = m["tiny_generation"]["P8_2x1"]
    per_chunk = ((t2["ray_s"] - t2["plain_s"]) - (t1["ray_s"] - t1["plain_s"])) / (t2["chunks"] - t1["chunks"])
    fixed = max(0.0, (t1["ray_s"] - t1["plain_s"]) - per_chunk * t1["chunks"])
    ask = {int(k): v for k, v in m["ask_tell_s"].items()}
    per_genome_opt = (ask[10000] - ask[100]) / 9900
    opt0 = ask[100] - 100 * per_genome_opt
    bytes_per_eval = m["bytes_per_evaluation"]["genome"] + m["bytes_per_evaluation"]["results_one_start"]
    link = 125e6  # driver's link, bytes/s (1 Gbit/s)
    checkpoint = 0.05  # s, the checkpoint's write and fsync (measured by python -m shoal.evolve)
    rows = []
    for n in (10, 100, 1000):
        actors = max(1, n // cores_per_node) if n >= cores_per_node else 1
        cpa = n // actors
        for p in (100, 1000, 10000):
            chunks = min(p, 2 * actors)
            waves = math.ceil(p / n)
            t = (
                waves * eval_s
                + fixed
                + per_chunk * chunks
                + opt0
                + per_genome_opt * p
                + p * bytes_per_eval / link
                + checkpoint
            )
            rows.append({"cores": n, "population": p, "actors": actors, "cpus_per_actor": cpa, "efficiency": p * eval_s / n / t})
    return {"per_chunk_s": per_chunk, "fixed_s": fixed, "opt_s": [opt0, per_genome_opt], "rows": rows}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", metavar="JSON", help="print the model fitted to this output of the script, and stop")
    ap.add_argument("--eval-s", type=float, default=22.0, help="cost of one evaluation for the model, s")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--population", type=int, default=24)
    ap.add_argument("--duration", type=float, default=4.0)
    a = ap.parse_args()
    if a.model:
        with open(a.model) as f:
            print(json.dumps(model(json.load(f), a.eval_s), indent=1))
        return
    import ray

    import shoal
    from shoal.distributed import RayEvaluator

    spec = shoal.EvaluationSpec.from_ron(SPEC.format(duration=a.duration))
    tiny = shoal.EvaluationSpec.from_ron(SPEC.format(duration=0.01))
    rng = np.random.default_rng(1)
    g = rng.uniform(spec.lower, spec.upper, size=(a.population, spec.genome_length))
    out = {"population": a.population, "duration_s": a.duration, "rounds": a.rounds}

    # 4 logical CPUs on the 2 cores: both evaluators' actors are up, only one computes at a time.
    ray.init(num_cpus=4, _node_ip_address="127.0.0.1", include_dashboard=False, log_to_driver=False)
    ev1 = RayEvaluator(actors=1, cpus_per_actor=2, chunks_per_actor=2)
    ev2 = RayEvaluator(actors=2, cpus_per_actor=1, chunks_per_actor=2)
    ref = shoal.evaluate(g, spec, threads=2)
    for ev in (ev1, ev2):  # warm: specs built, pools started
        r = ev.evaluate(g, spec)
        assert r.fitness.tobytes() == ref.fitness.tobytes()
    rows = {"plain_2_threads": [], "ray_1_actor_2_cpus": [], "ray_2_actors_1_cpu": []}
    for _ in range(a.rounds):
        rows["plain_2_threads"].append(timed(lambda: shoal.evaluate(g, spec, threads=2))[0])
        rows["ray_1_actor_2_cpus"].append(timed(lambda: ev1.evaluate(g, spec))[0])
        rows["ray_2_actors_1_cpu"].append(timed(lambda: ev2.evaluate(g, spec))[0])
    med = {k: statistics.median(v) for k, v in rows.items()}
    out["generation_s_median"] = med
    out["generation_s_all"] = rows
    out["overhead_vs_plain_median_of_pairs"] = {
        k: statistics.median([x / p - 1 for x, p in zip(rows[k], rows["plain_2_threads"])])
        for k in ("ray_1_actor_2_cpus", "ray_2_actors_1_cpu")
    }
    out["evaluations_per_hour"] = {k: a.population * 3600 / v for k, v in med.items()}
    out["per_evaluation_cpu_s"] = statistics.median(ref.wall_s.tolist())

    # Fixed cost of a generation on Ray: evaluations of 0.01 s simulated (about 1 ms each).
    gt = rng.uniform(tiny.lower, tiny.upper, size=(100, tiny.genome_length))
    fixed = {}
    for p in (8, 100):
        plain = statistics.median([timed(lambda: shoal.evaluate(gt[:p], tiny, threads=2))[0] for _ in range(7)])
        for name, ev in (("1x2", ev1), ("2x1", ev2)):
            ts = []
            for _ in range(7):
                ts.append(timed(lambda: ev.evaluate(gt[:p], tiny))[0])
            fixed[f"P{p}_{name}"] = {
                "ray_s": statistics.median(ts),
                "plain_s": plain,
                "chunks": ev.stats["chunks"],
                "submit_s": ev.stats["submit_s"],
                "concat_s": ev.stats["concat_s"],
            }
    out["tiny_generation"] = fixed

    # Bytes per evaluation crossing: a chunk's arguments and its results, pickled.
    r1 = shoal.evaluate(g[:1], spec)
    out["bytes_per_evaluation"] = {
        "genome": len(pickle.dumps(g[:1])),
        "results_one_start": len(pickle.dumps(r1)),
        "results_json_field": len(r1.json),
    }
    ev1.shutdown()
    ev2.shutdown()
    ray.shutdown()

    # The optimiser: ask + tell with pycma, 6 genes, for populations 100 to 10,000.
    import cma

    opt = {}
    for p in (100, 1000, 10000):
        es = cma.CMAEvolutionStrategy([0.5] * 6, 0.3, {"popsize": p, "verbose": -9, "seed": 1})
        ts = []
        for _ in range(3):
            t = time.perf_counter()
            x = es.ask()
            es.tell(x, [float(np.sum(np.square(v))) for v in x])
            ts.append(time.perf_counter() - t)
        opt[p] = statistics.median(ts)
    out["ask_tell_s"] = opt

    # Cost of one evaluation in the particle cloud, per simulated second.
    cloud = shoal.EvaluationSpec.from_ron(CLOUD.format(duration=1.0))
    gc = rng.uniform(cloud.lower, cloud.upper, size=(2, cloud.genome_length))
    rc = shoal.evaluate(gc, cloud, threads=1)
    out["cloud_cpu_s_per_simulated_s"] = statistics.median(rc.wall_s.tolist())
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
