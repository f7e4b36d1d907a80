"""shoal: soft-bodied swimmers in particle-based fluids, on shoal's Rust core.

Units are SI throughout: metres, seconds, radians, kilograms. The guide is ``docs/python.md``.

- ``Scenario``: a scenario file (``load``, ``from_ron``, ``validate``, ``to_ron``); errors raise
  ``ScenarioError`` with the CLI's ``file:line:column`` message.
- ``Simulation``: one run, stepped from Python; particle state as ``(N, 2) float32`` arrays.
- ``EvaluationSpec``, ``Encoding``: how genomes become swimmers and are scored.
- ``open_loop_swimmer(text)``: a triangle or soft body driven edge by edge from Python.
- ``evaluate(genomes, spec)``: a batch on the Rust pool with the GIL released, the same numbers
  as ``shoal evaluate``.
- ``shoal.gym`` (Gymnasium environments), ``shoal.adapters`` (pycma, EvoTorch, neat-python).
"""

from ._shoal import (
    FAILED_FITNESS,
    Encoding,
    EvaluationSpec,
    OpenLoopSwimmer,
    Pose,
    Scenario,
    ScenarioError,
    Simulation,
    SimulationError,
    SpecError,
    __version__,
    open_loop_swimmer,
)
from ._evaluate import Results, evaluate

__all__ = [
    "FAILED_FITNESS",
    "Encoding",
    "EvaluationSpec",
    "OpenLoopSwimmer",
    "Pose",
    "Results",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "SpecError",
    "__version__",
    "evaluate",
    "open_loop_swimmer",
]
