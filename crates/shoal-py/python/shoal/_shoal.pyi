"""Type stubs of the native module ``shoal._shoal`` (units: m, s, rad, kg)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
FAILED_FITNESS: float

_Path = Union[str, "PathLike[str]"]

class ScenarioError(ValueError):
    """Unreadable, malformed or impossible scenario; message ``FILE:LINE:COLUMN: field `f`: ...``."""

class SpecError(ValueError):
    """Invalid evaluation spec or encoding, or a genome that cannot be decoded."""

class SimulationError(RuntimeError):
    """A run that stopped: unstable, past a resource limit, or an unwritable file."""

class Pose:
    """The swimmer's pose."""

    @property
    def center(self) -> Tuple[float, float]:
        """Centre, m."""
    @property
    def heading(self) -> float:
        """Heading, rad (left turns positive)."""
    @property
    def front(self) -> Tuple[float, float]:
        """Front point, m."""

class Scenario:
    """A validated scenario (immutable, picklable)."""

    @staticmethod
    def load(path: _Path) -> Scenario: ...
    @staticmethod
    def from_ron(text: str, origin: str = "<string>") -> Scenario: ...
    def validate(self) -> None: ...
    def to_ron(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def duration(self) -> float:
        """Simulated time of each run, s."""
    @property
    def seed(self) -> int: ...
    @property
    def run_count(self) -> int: ...
    @property
    def steps(self) -> int: ...
    @property
    def dt(self) -> float:
        """Time step, s."""
    @property
    def environment(self) -> str: ...
    @property
    def swimmer(self) -> str:
        """The swimmer and its controller as RON text (the ``swimmer:`` field)."""
    def starts(self) -> List[Tuple[Tuple[float, float], float]]:
        """``[((x, y), heading), ...]``, m and rad."""
    def with_runs(self, runs: int) -> Scenario: ...
    def with_duration(self, duration: float) -> Scenario: ...
    def with_seed(self, seed: int) -> Scenario: ...
    def simulation(self, run: int = 0) -> Simulation: ...

class Encoding:
    """Gene names, bounds and decoding of genomes into swimmers."""

    @staticmethod
    def from_ron(text: str) -> Encoding: ...
    def to_ron(self) -> str: ...
    @property
    def gene_names(self) -> List[str]: ...
    @property
    def lower(self) -> npt.NDArray[np.float64]: ...
    @property
    def upper(self) -> npt.NDArray[np.float64]: ...
    def center(self) -> npt.NDArray[np.float64]: ...
    def decode(self, genome: Any) -> str:
        """The swimmer as RON text (genes clipped to their bounds)."""
    def __len__(self) -> int: ...

class EvaluationSpec:
    """How genomes are scored (immutable, picklable as JSON)."""

    @staticmethod
    def from_ron(text: str, origin: str = "<string>") -> EvaluationSpec: ...
    @staticmethod
    def from_json(text: str) -> EvaluationSpec: ...
    @staticmethod
    def load(path: _Path) -> EvaluationSpec: ...
    def to_ron(self) -> str: ...
    def to_json(self) -> str: ...
    @property
    def encoding(self) -> Encoding: ...
    @property
    def seed(self) -> int: ...
    @property
    def duration(self) -> float:
        """Simulated time of each run, s."""
    @property
    def start_count(self) -> int: ...
    @property
    def genome_length(self) -> int: ...
    @property
    def gene_names(self) -> List[str]: ...
    @property
    def lower(self) -> npt.NDArray[np.float64]: ...
    @property
    def upper(self) -> npt.NDArray[np.float64]: ...
    def with_duration(self, duration: float) -> EvaluationSpec: ...
    def with_seed(self, seed: int) -> EvaluationSpec: ...
    def decode(self, genome: Any, seed: Optional[int] = None) -> str:
        """The scenario of the runs evaluating ``genome`` makes, as RON text."""
    def scenario(self, genome: Any, seed: Optional[int] = None) -> Scenario: ...

class Simulation:
    """One run of a scenario, stepped from Python."""

    def __init__(self, scenario: Scenario, run: int = 0) -> None: ...
    def step(self, n: int = 1) -> None:
        """``n`` steps of ``dt`` s (GIL released)."""
    def set_drive(self, drives: List[Tuple[float, float]]) -> None:
        """Stroke from now on: ``(amplitude m, phase rad)`` per actuated edge."""
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def steps(self) -> int: ...
    @property
    def dt(self) -> float:
        """Time step, s."""
    @property
    def scenario_steps(self) -> int: ...
    @property
    def source(self) -> Tuple[float, float]:
        """Gradient source, m."""
    @property
    def pose(self) -> Pose: ...
    @property
    def center_velocity(self) -> Tuple[float, float]:
        """Mass-weighted mean velocity of the swimmer, m/s, world frame."""
    @property
    def sensors(self) -> List[float]:
        """Distance of each sensor node to the source now, m."""
    @property
    def edges(self) -> List[Tuple[int, int]]: ...
    @property
    def actuated_edges(self) -> List[int]: ...
    def edge_lengths(self) -> npt.NDArray[np.float32]:
        """Current length of every spring, m."""
    def node_positions(self) -> npt.NDArray[np.float32]:
        """``(V, 2)`` node positions, m."""
    @property
    def particle_count(self) -> int: ...
    def positions(self) -> npt.NDArray[np.float32]:
        """``(N, 2)`` particle positions, m (a copy)."""
    def velocities(self) -> npt.NDArray[np.float32]:
        """``(N, 2)`` particle velocities, m/s (a copy)."""
    def run_recorded(self, path: _Path, steps: Optional[int] = None) -> Dict[str, Any]: ...
    def frame(
        self,
        width: int = 480,
        height: int = 480,
        view: float = 12.0,
        center: Optional[Tuple[float, float]] = None,
        max_speed: float = 2.0,
    ) -> npt.NDArray[np.uint8]:
        """``(height, width, 3)`` RGB image; ``view`` m wide."""

class OpenLoopSwimmer:
    """A triangle or soft body driven open loop (``Simulation.set_drive``), all drives zero."""

    @property
    def ron(self) -> str:
        """The swimmer as RON text (a scenario's ``swimmer:`` field)."""
    @property
    def kind(self) -> str:
        """``"Triangle"`` or ``"SoftBody"``."""
    @property
    def actuated_edges(self) -> int:
        """Actuated edges, in drive order."""
    @property
    def sensors(self) -> int:
        """Sensor vertices."""
    @property
    def base_lengths(self) -> List[float]:
        """Base rest length of each actuated edge, m."""
    @property
    def angular_frequency(self) -> float:
        """Angular frequency of the shared stroke, rad/s."""
    @property
    def start_time(self) -> float:
        """Unactuated warm-up, s."""

def open_loop_swimmer(swimmer: str, origin: str = "<swimmer>") -> OpenLoopSwimmer:
    """The swimmer of RON text ``swimmer`` with its controller replaced by open-loop drives;
    raises ``ScenarioError`` for unreadable text or a refused body, ``ValueError`` for a jet."""

def measure_names() -> List[str]: ...
def evaluate_raw(
    genomes: bytes,
    rows: int,
    cols: int,
    spec: EvaluationSpec,
    seeds: Optional[bytes] = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]: ...
def rust_batch_seconds(
    genomes: bytes, rows: int, cols: int, spec: EvaluationSpec, threads: Optional[int] = None
) -> float:
    """Seconds of ``evaluate_batch`` alone, timed inside Rust (for overhead measurements)."""
