"""Optimiser adapters: signs, unit box, failures ranking last."""

import numpy as np
import pytest

import shoal
from shoal.adapters import cma_objective, from_unit, to_unit


def test_cma_objective_is_minus_fitness_and_failures_rank_last(drag_spec):
    lo, hi = drag_spec.lower, drag_spec.upper
    x = [lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo), np.full(drag_spec.genome_length, np.nan)]
    values = cma_objective(drag_spec)(x)
    r = shoal.evaluate(np.array(x), drag_spec)
    assert isinstance(values, list) and len(values) == 3
    assert values == (-r.fitness).tolist()
    # pycma minimises: the failed genome has the largest value.
    assert values[2] == -shoal.FAILED_FITNESS and values[2] > max(values[:2])


def test_unit_box(drag_spec):
    u = np.array([[0.0] * 6, [1.0] * 6, [0.25] * 6])
    g = from_unit(drag_spec, u)
    assert np.allclose(g[0], drag_spec.lower) and np.allclose(g[1], drag_spec.upper)
    assert np.allclose(to_unit(drag_spec, g), u)
    f_unit = cma_objective(drag_spec, unit=True)(u)
    assert f_unit == cma_objective(drag_spec)(g)


def test_pycma_drives_it(drag_spec):
    cma = pytest.importorskip("cma")
    spec = drag_spec.with_duration(0.8)
    f = cma_objective(spec, unit=True)
    x, es = cma.fmin2(
        None, [0.5] * 6, 0.25,
        {"bounds": [0, 1], "popsize": 4, "maxiter": 2, "seed": 3, "verbose": -9},
        parallel_objective=f,
    )
    # Two generations of four, plus fmin2's evaluation of x0.
    assert es.countevals >= 8 and len(x) == 6
    # Its best value is our objective's at its best point (evaluation is deterministic).
    assert es.result.fbest == f([es.result.xbest])[0]


def test_evotorch_problem(drag_spec):
    pytest.importorskip("evotorch")  # heavy (torch): not among the CI's test tools
    import torch
    from evotorch.algorithms import SNES
    from shoal.adapters import evotorch_problem

    spec = drag_spec.with_duration(0.5)
    problem = evotorch_problem(spec, seed=5)
    assert problem.senses == ["max"] and problem.solution_length == spec.genome_length
    searcher = SNES(problem, stdev_init=0.1, popsize=4)
    searcher.step()
    searcher.step()
    pop = searcher.population
    assert len(pop) == 4 and pop.values.dtype == torch.float64
    # Each batch is one shoal.evaluate call: the same numbers, bit for bit.
    x = pop.values.detach().cpu().numpy()
    assert np.array_equal(pop.evals[:, 0].cpu().numpy(), shoal.evaluate(x, spec).fitness)
    # A failed genome scores FAILED_FITNESS, the worst value under "max".
    batch = problem.generate_batch(2)
    bad = torch.tensor(np.stack([x[0], np.full(spec.genome_length, np.nan)]))
    batch.set_values(bad)
    problem.evaluate(batch)
    f = batch.evals[:, 0].cpu().numpy()
    assert f[1] == shoal.FAILED_FITNESS and f[0] == pop.evals[0, 0].item()
