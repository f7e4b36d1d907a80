"""A Python controller against a Rust one, per env step (40 physics steps of 1 ms).

Paired rounds, one core: Swimmer B (the paper's sensor controller, in Rust) stepping 40 physics
steps at a time, against ``SwimmerEnv`` driven by a small Python policy (a linear map of the 10
observations through tanh), which adds the observation, the action and the reward in Python.

    RAYON_NUM_THREADS=1 taskset -c 1 python python/benchmarks/controller_cost.py "Drag(density: 1.0)"
    RAYON_NUM_THREADS=1 taskset -c 1 python python/benchmarks/controller_cost.py "OpenWater()"
"""
import os
import statistics
import sys
import time

os.environ.setdefault("RAYON_NUM_THREADS","1")
import numpy as np, shoal
from shoal.gym import SwimmerEnv
def scen(control):
    return shoal.Scenario.from_ron(f"""(environment: {ENV}, swimmer: Triangle(control: {control}),
      source: (5.0, 0.0), starts: List([(center: (0.0, 0.0), heading: 0.0)]), duration: 1000.0)""")
ENV = sys.argv[1]
r_rust, r_py = [], []
for k in range(5):
    sim = scen("Chemotaxis(SwimmerB)").simulation(0); sim.step(700)
    t=time.perf_counter()
    for _ in range(25): sim.step(40)
    rust = (time.perf_counter()-t)/25
    env = SwimmerEnv(task="chemotaxis", environment=ENV, max_actuated_edges=2, max_sensors=2)
    env.reset(seed=k)
    # a python policy: a fixed linear map of the observation
    W = np.random.default_rng(k).normal(size=(4, 10)).astype(np.float32) * 0.1
    obs = env._observation()
    t=time.perf_counter()
    for _ in range(25):
        obs, *_ = env.step(np.tanh(W @ obs))
    py = (time.perf_counter()-t)/25
    r_rust.append(rust); r_py.append(py)
    print(f"round {k}: Rust controller {1e3*rust:.3f} ms per 40 steps, Python policy env step {1e3*py:.3f} ms")
print(ENV, "median Rust", 1e3*statistics.median(r_rust), "ms; Python env step", 1e3*statistics.median(r_py), "ms; ratio", statistics.median([p/r for p,r in zip(r_py,r_rust)]))
