"""Evolve a controller network for chemotaxis with neat-python through the Gymnasium env.

Each genome's feed-forward network reads the 10 observations of
``shoal/SwimmerChemotaxis-v0`` sized for the triangle (``max_actuated_edges=2, max_sensors=2``:
sensor distances, actuated side lengths, body-frame velocity, heading to the source, pacemaker
phase) every env step (40 physics steps, 0.04 s) and sets the stroke of the two sides
(``shoal.adapters.neat_eval_genomes``). Fitness: the mean approach to the
source over the episodes (m). Genomes run in Python threads, one env each: the physics steps
release the GIL, so two threads use two cores.

Writes ``OUT/fitness.png`` (best and mean fitness per generation, and the best network's path
beside Swimmer B's, the paper's hand-designed Rust controller, from the same start) and prints
the per-env-step cost of the Python network against the physics.

    python python/examples/neat_chemotaxis.py --generations 5 --population 16 --episode-steps 100 --out out/neat_chemotaxis
"""

import argparse
import math
import pathlib
import sys
import tempfile
import time
from typing import List, Optional

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import neat
import numpy as np

import shoal
from shoal.adapters import neat_eval_genomes
from shoal.gym import SwimmerEnv

CONFIG = """
[NEAT]
fitness_criterion     = max
fitness_threshold     = 1000
pop_size              = {pop}
reset_on_extinction   = True
no_fitness_termination = True

[DefaultGenome]
num_inputs            = 10
num_outputs           = 4
num_hidden            = 0
feed_forward          = True
initial_connection    = full_direct
activation_default    = tanh
activation_mutate_rate = 0.0
activation_options    = tanh
aggregation_default   = sum
aggregation_mutate_rate = 0.0
aggregation_options   = sum
bias_init_mean        = 0.0
bias_init_stdev       = 1.0
bias_init_type        = gaussian
bias_max_value        = 5.0
bias_min_value        = -5.0
bias_mutate_power     = 0.5
bias_mutate_rate      = 0.7
bias_replace_rate     = 0.1
compatibility_disjoint_coefficient = 1.0
compatibility_weight_coefficient   = 0.5
conn_add_prob         = 0.3
conn_delete_prob      = 0.2
enabled_default       = True
enabled_mutate_rate   = 0.01
enabled_rate_to_true_add = 0.0
enabled_rate_to_false_add = 0.0
node_add_prob         = 0.2
node_delete_prob      = 0.1
response_init_mean    = 1.0
response_init_stdev   = 0.0
response_init_type    = gaussian
response_max_value    = 5.0
response_min_value    = -5.0
response_mutate_power = 0.0
response_mutate_rate  = 0.0
response_replace_rate = 0.0
weight_init_mean      = 0.0
weight_init_stdev     = 1.0
weight_init_type      = gaussian
weight_max_value      = 5
weight_min_value      = -5
weight_mutate_power   = 0.5
weight_mutate_rate    = 0.8
weight_replace_rate   = 0.1

[DefaultSpeciesSet]
compatibility_threshold = 3.0

[DefaultStagnation]
species_fitness_func = max
max_stagnation       = 20
species_elitism      = 2

[DefaultReproduction]
elitism            = 2
survival_threshold = 0.2
min_species_size   = 2
"""


def path_of(env: SwimmerEnv, policy, seed: int):
    """Centre positions of one episode under ``policy(obs) -> action``."""
    obs, _ = env.reset(seed=seed)
    points = [env.simulation.pose.center]
    done = False
    while not done:
        obs, _, term, trunc, _ = env.step(policy(obs))
        points.append(env.simulation.pose.center)
        done = term or trunc
    return np.array(points)


def swimmer_b_path(env: SwimmerEnv, seed: int, steps: int):
    """Swimmer B (the paper's sensor controller, in Rust) from the env's start for ``seed``,
    and its cost per physics step, s."""
    env.reset(seed=seed)
    start = env.simulation.pose
    heading = start.heading
    text = f"""(
    environment: {env.environment},
    swimmer: Triangle(control: Chemotaxis(SwimmerB)),
    source: {env.simulation.source!r},
    starts: List([(center: {start.center!r}, heading: {heading!r})]),
    duration: 1000.0,
)"""
    sim = shoal.Scenario.from_ron(text).simulation(0)
    points = [sim.pose.center]
    sim.step(round(0.7 / sim.dt))  # the same warm-up the env runs in reset
    t = time.perf_counter()
    for _ in range(steps):
        sim.step(env.steps_per_action)
        points.append(sim.pose.center)
    per_step = (time.perf_counter() - t) / (steps * env.steps_per_action)
    return np.array(points), per_step


def main(argv: Optional[List[str]] = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--generations", type=int, default=5)
    ap.add_argument("--population", type=int, default=16)
    ap.add_argument("--episode-steps", type=int, default=100, help="env steps of 0.04 s")
    ap.add_argument("--episodes", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--environment", default="OpenWater()", help="RON, e.g. 'Drag(density: 1.0)'")
    ap.add_argument("--out", default="out/neat_chemotaxis")
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    def make_env():
        # Slots for the triangle's two sides and two sensors only: no padding to learn past.
        return SwimmerEnv(task="chemotaxis", environment=args.environment,
                          max_episode_steps=args.episode_steps, max_actuated_edges=2,
                          max_sensors=2)

    with tempfile.NamedTemporaryFile("w", suffix=".cfg", delete=False) as f:
        f.write(CONFIG.format(pop=args.population))
    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                         neat.DefaultStagnation, f.name)
    import random
    random.seed(args.seed)  # neat-python draws from Python's random module
    population = neat.Population(config)
    stats = neat.StatisticsReporter()
    population.add_reporter(stats)
    eval_genomes = neat_eval_genomes(make_env, episodes=args.episodes, seed=args.seed,
                                     threads=args.threads)
    t = time.perf_counter()
    best = population.run(eval_genomes, args.generations)
    wall = time.perf_counter() - t
    best_fit = [g.fitness for g in stats.most_fit_genomes]
    mean_fit = stats.get_fitness_mean()
    for g, (b, m) in enumerate(zip(best_fit, mean_fit)):
        print(f"generation {g:3d}: best {b:.3f} m, mean {m:.3f} m")

    # Per env step: the Python side (network + observation + action) against the physics.
    env = make_env()
    net = neat.nn.FeedForwardNetwork.create(best, config)
    obs, _ = env.reset(seed=args.seed)
    py_s = phys_s = 0.0
    n = min(args.episode_steps, 50)
    for _ in range(n):
        t0 = time.perf_counter()
        action = np.clip(np.asarray(net.activate(obs.tolist()), dtype=np.float32), -1, 1)
        t1 = time.perf_counter()
        obs, *_ = env.step(action)
        t2 = time.perf_counter()
        py_s += t1 - t0
        phys_s += t2 - t1
    policy = lambda o: np.clip(np.asarray(net.activate(o.tolist()), dtype=np.float32), -1, 1)
    path = path_of(make_env(), policy, args.seed)
    b_path, b_per_step = swimmer_b_path(make_env(), args.seed, args.episode_steps)
    timing = dict(
        network_per_env_step_s=py_s / n,
        env_step_s=phys_s / n,
        env_physics_steps=env.steps_per_action,
        rust_controller_per_physics_step_s=b_per_step,
        evolution_wall_s=wall,
    )
    print(f"per env step ({env.steps_per_action} physics steps): network {1e6 * py_s / n:.0f} us, "
          f"env.step {1e3 * phys_s / n:.2f} ms; Swimmer B (Rust controller) "
          f"{1e3 * b_per_step * env.steps_per_action:.2f} ms for the same physics")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
    a1.plot(best_fit, label="best")
    a1.plot(mean_fit, label="mean")
    a1.set_xlabel("generation")
    a1.set_ylabel("approach to the source (m)")
    a1.legend()
    a2.plot(path[:, 0], path[:, 1], label="best network")
    a2.plot(b_path[:, 0], b_path[:, 1], label="Swimmer B (Rust)")
    a2.plot(*env.simulation.source, "r*", markersize=12, label="source")
    a2.plot(*path[0], "ko")
    a2.set_aspect("equal")
    a2.set_xlabel("x (m)")
    a2.set_ylabel("y (m)")
    a2.legend()
    fig.suptitle(f"neat-python chemotaxis ({args.episode_steps * 0.04:g} s episodes, {args.environment})")
    fig.tight_layout()
    fig.savefig(out / "fitness.png", dpi=100)
    print("wrote", out / "fitness.png")
    return dict(best=best_fit, mean=mean_fit, timing=timing)


if __name__ == "__main__":
    main(sys.argv[1:])
