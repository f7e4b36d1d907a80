"""``shoal.evaluate``: one call per batch into the Rust pool, and its ``Results``."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _shoal
from ._shoal import EvaluationSpec

MEASURE_NAMES: List[str] = list(_shoal.measure_names())


@dataclass
class Results:
    """The evaluations of a batch, row ``i`` for genome ``i``: plain numpy arrays and strings,
    picklable, with no reference to the spec or the simulation.

    Attributes:
        fitness: ``(P,)`` float64, mean fitness over the starts, higher is better;
            ``FAILED_FITNESS`` (-1e9) for a failed genome.
        fitness_std: ``(P,)`` float64, standard deviation over the starts.
        failed: ``(P,)`` bool, the evaluation failed (invalid genome, refused body, unstable run).
        reasons: why each failed genome failed (``None`` for the others).
        seeds: ``(P,)`` uint64, seed of each genome's random starts.
        wall_s: ``(P,)`` float64, wall-clock time of each evaluation, s.
        per_start: ``(P, S)`` float64, fitness of each start (NaN for a failed genome).
        measures: ``(P, S, K)`` float64, the measures of each start, named by
            ``measure_names`` (m, rad, m/s, J, kg, s; NaN for a failed genome).
        measure_names: the ``K`` names of the last axis of ``measures``.
        json: the evaluations as ``shoal evaluate`` writes them (a JSON list of its
            ``evaluation`` records); ``records()`` parses it.
    """

    fitness: np.ndarray
    fitness_std: np.ndarray
    failed: np.ndarray
    reasons: List[Optional[str]]
    seeds: np.ndarray
    wall_s: np.ndarray
    per_start: np.ndarray
    measures: np.ndarray
    measure_names: List[str] = field(default_factory=lambda: list(MEASURE_NAMES))
    json: str = "[]"

    def __len__(self) -> int:
        return len(self.fitness)

    def measure(self, name: str) -> np.ndarray:
        """The ``(P, S)`` array of one measure, e.g. ``"forward"`` (m)."""
        return self.measures[:, :, self.measure_names.index(name)]

    def records(self) -> List[Dict[str, Any]]:
        """Every evaluation as the dict ``shoal evaluate`` writes in its ``evaluation`` field."""
        return json.loads(self.json)


def evaluate(
    genomes: Any,
    spec: EvaluationSpec,
    threads: Optional[int] = None,
    seeds: Optional[Sequence[int]] = None,
) -> Results:
    """Evaluates a batch of genomes under ``spec`` on the Rust thread pool.

    Args:
        genomes: ``(P, G)`` array-like of float64 genes (``G = spec.genome_length``); genes
            outside their bounds are clipped, as in ``shoal evaluate``.
        spec: the evaluation spec.
        threads: worker threads (one genome per task); ``None`` uses rayon's global pool (all
            cores, or ``RAYON_NUM_THREADS``). Results do not depend on it.
        seeds: one seed per genome for its random starts; ``None`` gives every genome the
            spec's seed (common random numbers).

    Returns:
        ``Results``: a pure function of (genome, spec, seed) per row, bit-identical to the
        ``evaluation`` records of ``shoal evaluate`` on the same genomes (``wall_s`` aside).

    A genome that cannot be evaluated (wrong length, non-finite gene, refused body, unstable
    run) is flagged in ``failed`` with ``FAILED_FITNESS``; it never raises. The GIL is released
    for the whole batch, so other Python threads keep running.
    """
    g = np.ascontiguousarray(genomes, dtype=np.float64)
    if g.ndim != 2:
        raise ValueError(f"genomes must be a (P, G) array, got shape {g.shape}")
    s = None
    if seeds is not None:
        sa = np.ascontiguousarray(seeds, dtype=np.uint64)
        if sa.shape != (g.shape[0],):
            raise ValueError(f"seeds must have shape ({g.shape[0]},), got {sa.shape}")
        s = sa.tobytes()
    raw = _shoal.evaluate_raw(g.tobytes(), g.shape[0], g.shape[1], spec, s, threads)
    return Results(
        fitness=raw["fitness"],
        fitness_std=raw["fitness_std"],
        failed=raw["failed"],
        reasons=list(raw["reasons"]),
        seeds=raw["seeds"],
        wall_s=raw["wall_s"],
        per_start=raw["per_start"],
        measures=raw["measures"],
        json=raw["json"],
    )
