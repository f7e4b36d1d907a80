"""Step a tank of the paper's water with a swimmer in it and plot the particle velocities.

Loads a scenario (default ``scenarios/gait_forward_tank.ron``: the forward gait in the 20 m
tank), steps it for ``--seconds`` of simulated time, then draws the water's velocity field with
a matplotlib quiver (arrows from ``Simulation.velocities()``, an ``(N, 2) float32`` copy)
beside shoal-render's frame of the same moment (``Simulation.frame()``). Writes
``OUT/water.png``.

    python python/examples/inspect_water.py --seconds 2 --out out/inspect_water
"""

import argparse
import pathlib
import sys
import time
from typing import List, Optional

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import shoal

REPO = pathlib.Path(__file__).resolve().parents[2]


def main(argv: Optional[List[str]] = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=str(REPO / "scenarios" / "gait_forward_tank.ron"))
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated time to step, s")
    ap.add_argument("--window", type=float, default=6.0, help="side of the plotted square, m")
    ap.add_argument("--out", default="out/inspect_water")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    sim = shoal.Scenario.load(args.scenario).simulation(0)
    steps = round(args.seconds / sim.dt)
    t = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t
    pos, vel = sim.positions(), sim.velocities()
    speed = np.linalg.norm(vel, axis=1)
    print(f"{sim.particle_count} particles, {steps} steps in {wall:.1f} s "
          f"({1e3 * wall / steps:.2f} ms a step); median speed {np.median(speed):.3f} m/s, "
          f"max {speed.max():.3f} m/s")

    cx, cy = sim.pose.center
    half = args.window / 2
    near = (np.abs(pos[:, 0] - cx) < half) & (np.abs(pos[:, 1] - cy) < half)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 5))
    # Arrows scaled so that the 95th percentile of speed in view is 0.3 m long.
    p95 = float(np.percentile(speed[near], 95)) if near.any() else 1.0
    q = a1.quiver(pos[near, 0], pos[near, 1], vel[near, 0], vel[near, 1], speed[near],
                  cmap="viridis", angles="xy", scale_units="xy", scale=max(p95, 1e-6) / 0.3,
                  width=0.003, clim=(0.0, p95))
    fig.colorbar(q, ax=a1, label="speed (m/s)")
    nodes = sim.node_positions()
    if len(nodes):
        a1.fill(nodes[:, 0], nodes[:, 1], color="k", alpha=0.6, label="swimmer")
    a1.set_xlim(cx - half, cx + half)
    a1.set_ylim(cy - half, cy + half)
    a1.set_aspect("equal")
    a1.set_xlabel("x (m)")
    a1.set_ylabel("y (m)")
    a1.set_title(f"particle velocities at t = {sim.time:.2f} s (0.3 m arrow = {p95:.2f} m/s)", fontsize=10)
    a2.imshow(sim.frame(width=400, height=400, view=args.window, max_speed=max(p95, 1e-3)))
    a2.set_axis_off()
    a2.set_title(f"shoal-render frame (speed 0-{p95:.2f} m/s)")
    fig.tight_layout()
    fig.savefig(out / "water.png", dpi=100)
    print("wrote", out / "water.png")
    return dict(particles=sim.particle_count, median_speed=float(np.median(speed)), wall_s=wall)


if __name__ == "__main__":
    main(sys.argv[1:])
