"""Thin adapters between ``shoal.evaluate`` and the optimisers evolutionary robotics uses.

Parallelism happens inside the Rust call (or, for Python controllers, in threads whose physics
steps release the GIL), never through pickled closures on a process pool.

- pycma: ``cma_objective(spec)`` is a ``parallel_objective`` (a list of solutions to a list of
  values). pycma minimises, so it returns ``-fitness``; a failed genome scores
  ``-FAILED_FITNESS`` = +1e9 and ranks last.
- EvoTorch: ``evotorch_problem(spec)`` is a ``Problem`` (sense ``"max"``) whose
  ``_evaluate_batch`` makes one ``shoal.evaluate`` call per batch (needs ``evotorch``).
- neat-python: ``neat_eval_genomes(...)`` is an ``eval_genomes(genomes, config)`` that runs each
  genome's network as the controller of a ``shoal.gym.SwimmerEnv`` episode.

Optimisers that work best in a unit box (CMA-ES with one step size for genes of different
units) can search ``u`` in ``[0, 1]^G`` and map it with ``from_unit`` (gene = lo + u (hi - lo)),
as ``shoal evolve`` does; ``unit=True`` does that inside the objective.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Iterable, List, Optional, Sequence

import numpy as np

from ._evaluate import evaluate
from ._shoal import EvaluationSpec


def from_unit(spec: EvaluationSpec, u: Any) -> np.ndarray:
    """Genes of unit-box points: ``lo + u (hi - lo)`` per gene (``u`` of shape ``(..., G)``)."""
    lo, hi = spec.lower, spec.upper
    return lo + np.asarray(u, dtype=np.float64) * (hi - lo)


def to_unit(spec: EvaluationSpec, genes: Any) -> np.ndarray:
    """Unit-box points of genes (a gene with ``lo == hi`` maps to 0.5)."""
    lo, hi = spec.lower, spec.upper
    span = np.where(hi > lo, hi - lo, 1.0)
    return np.where(hi > lo, (np.asarray(genes, dtype=np.float64) - lo) / span, 0.5)


def cma_objective(
    spec: EvaluationSpec,
    threads: Optional[int] = None,
    unit: bool = False,
    seeds: Optional[Callable[[int], Sequence[int]]] = None,
) -> Callable[[Sequence[Any]], List[float]]:
    """A pycma ``parallel_objective``: ``f(list of solutions) -> list of -fitness``.

    Use it as ``es.tell(X, f(X))`` after ``X = es.ask()``, or
    ``cma.fmin2(None, x0, sigma0, parallel_objective=f)``. With ``unit=True`` solutions are
    unit-box points (``from_unit``). ``seeds(n)``, if given, gives the seeds of a batch of
    ``n`` (e.g. new random starts every generation); by default every genome has the spec's.
    """

    def parallel_objective(solutions: Sequence[Any]) -> List[float]:
        x = np.asarray(solutions, dtype=np.float64)
        genes = from_unit(spec, x) if unit else x
        s = None if seeds is None else seeds(len(genes))
        return (-evaluate(genes, spec, threads=threads, seeds=s).fitness).tolist()

    return parallel_objective


def evotorch_problem(
    spec: EvaluationSpec,
    threads: Optional[int] = None,
    **problem_kwargs: Any,
):
    """An EvoTorch ``Problem`` maximising ``spec``'s fitness over genomes within its bounds;
    ``_evaluate_batch`` evaluates the whole batch in one ``shoal.evaluate`` call. Extra keyword
    arguments go to ``Problem`` (e.g. ``num_actors`` to split batches over Ray actors, each of
    which then calls ``shoal.evaluate`` on its share). Needs ``evotorch`` and torch (evotorch
    0.6.1 imports with torch 2.10, not with 2.16, which dropped ``torch.jit.script``)."""
    import torch
    from evotorch import Problem

    class ShoalProblem(Problem):
        def __init__(self) -> None:
            super().__init__(
                "max",
                solution_length=spec.genome_length,
                initial_bounds=(spec.lower.tolist(), spec.upper.tolist()),
                dtype=torch.float64,
                **problem_kwargs,
            )
            self.spec = spec

        def _evaluate_batch(self, batch) -> None:
            x = batch.values.detach().cpu().numpy()
            r = evaluate(x, self.spec, threads=threads)
            batch.set_evals(torch.as_tensor(r.fitness, dtype=torch.float64))

    return ShoalProblem()


def neat_eval_genomes(
    make_env: Callable[[], Any],
    episodes: int = 1,
    seed: int = 0,
    threads: int = 1,
) -> Callable[[Iterable[Any], Any], None]:
    """A neat-python ``eval_genomes(genomes, config)``: each genome's feed-forward network
    drives a ``SwimmerEnv`` from ``make_env()`` for ``episodes`` episodes (seeds ``seed``,
    ``seed + 1``, ...; the same for every genome), and its fitness is the mean return.

    The network reads the observation and gives the action, its outputs clipped to
    ``[-1, 1]`` (use ``activation_default = tanh``; ``num_inputs`` = the observation's size,
    ``num_outputs`` = the action's: 10 and 4 for the triangle in an env made with
    ``max_actuated_edges=2, max_sensors=2``).
    ``threads`` > 1 runs genomes in Python threads, one env each: the physics steps release
    the GIL, so they overlap while the networks take turns.
    """
    import neat

    def run(genome: Any, config: Any, env: Any) -> float:
        net = neat.nn.FeedForwardNetwork.create(genome, config)
        total = 0.0
        for e in range(episodes):
            obs, _ = env.reset(seed=seed + e)
            done = False
            while not done:
                action = np.clip(np.asarray(net.activate(obs.tolist()), dtype=np.float32), -1, 1)
                obs, reward, terminated, truncated, _ = env.step(action)
                total += reward
                done = terminated or truncated
        return total / episodes

    def eval_genomes(genomes: Iterable[Any], config: Any) -> None:
        items = list(genomes)
        if threads <= 1:
            env = make_env()
            for _, g in items:
                g.fitness = run(g, config, env)
            return
        envs = [make_env() for _ in range(threads)]
        chunks = [items[k::threads] for k in range(threads)]

        def work(k: int) -> None:
            for _, g in chunks[k]:
                g.fitness = run(g, config, envs[k])

        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(work, range(threads)))

    return eval_genomes
