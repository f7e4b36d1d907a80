"""Env steps per second of ``shoal/Swimmer-v0`` in the reduced environment, on one core.

Runs ``--episodes`` episodes of ``--steps`` env steps with random actions on a one-thread pool
(``RAYON_NUM_THREADS=1``, set before shoal starts its pool), and prints env steps/s (each 40
physics steps of 1 ms), the physics steps/s, and the share of an env step spent outside
``Simulation.step`` (observation, action, reward in Python).

    RAYON_NUM_THREADS=1 taskset -c 0 python python/benchmarks/env_steps.py
"""

import argparse
import os
import statistics
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import shoal.gym  # noqa: E402,F401
from shoal.gym import SwimmerEnv  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--environment", default="OpenWater()")
    args = ap.parse_args()
    env = SwimmerEnv(environment=args.environment, max_episode_steps=args.steps)
    rates, inside = [], []
    for e in range(args.episodes):
        env.reset(seed=e)
        rng = np.random.default_rng(e)
        sim = env.simulation
        step = sim.step
        in_step = 0.0

        def timed(n=1):
            nonlocal in_step
            t = time.perf_counter()
            step(n)
            in_step += time.perf_counter() - t

        # Time Simulation.step inside the env step (the rest is the Python side).
        env._sim = _Timed(sim, timed)
        t = time.perf_counter()
        for _ in range(args.steps):
            env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        wall = time.perf_counter() - t
        env._sim = sim
        rates.append(args.steps / wall)
        inside.append(in_step / wall)
        print(f"episode {e}: {args.steps / wall:.1f} env steps/s, "
              f"{100 * (1 - in_step / wall):.1f} % outside Simulation.step")
    m = statistics.median(rates)
    print(f"{args.environment}: median {m:.1f} env steps/s ({40 * m:.0f} physics steps/s), "
          f"{100 * (1 - statistics.median(inside)):.1f} % of the time outside Simulation.step")


class _Timed:
    """The simulation with its ``step`` timed."""

    def __init__(self, sim, step):
        self._sim, self.step = sim, step

    def __getattr__(self, name):
        return getattr(self._sim, name)


if __name__ == "__main__":
    main()
