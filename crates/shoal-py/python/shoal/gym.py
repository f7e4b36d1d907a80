"""Gymnasium environments of the paper's triangular swimmer.

``import shoal.gym`` registers:

- ``shoal/Swimmer-v0``: swim forwards. Reward: progress along the start heading, m per env step.
- ``shoal/SwimmerChemotaxis-v0``: reach the gradient source from a random start 3-6 m away.
  Reward: the decrease of the distance to the source, m per env step; terminated within 1 m.

(or ``gymnasium.make("shoal.gym:shoal/Swimmer-v0")`` imports it for you.)

Both run the swimmer in the reduced environment (``OpenWater()``, a patch of particle water that
follows the swimmer) unless ``environment=`` gives another (RON, e.g. ``"Drag(density: 1.0)"``
for a fast particle-free stand-in). One env step is ``steps_per_action`` physics steps of
1 ms (40 by default: 0.04 s, as MuJoCo's Swimmer). ``reset`` runs the pacemaker's unactuated
warm-up (0.7 s) so that every action acts. An episode is truncated after
``max_episode_steps`` env steps.

Action, ``Box(-1, 1, (4,))``: the stroke of the two actuated sides, as the paper's sensor
controllers set it, held for the env step: ``[amplitude_left, amplitude_right, phase_left,
phase_right]``, amplitude = 0.35 (a + 1) m (0 to 0.7 m), phase = pi a rad, on the shared
90 rad/s pacemaker (rest length = 2 m + amplitude sin(90 t + phase)).

Observation, ``Box(OBS_LOW, OBS_HIGH, (11,), float32)``:

====  =========================================================================  =====
0-1   sensor readings: distance of the back-left, back-right node to the source    m
2-4   side lengths: left, right, back                                              m
5-6   centroid velocity in the body frame: forward, leftward                       m/s
7-8   cos, sin of the heading relative to the goal direction (the source; for     -
      ``Swimmer-v0``, whose source is a beacon 50 m ahead, the start heading)
9-10  sin, cos of the pacemaker phase (90 t rad)                                   -
====  =========================================================================  =====

Every body gets these fixed spaces: this environment is the triangle only (soft bodies are
evaluated through ``shoal.evaluate`` and their encodings instead).
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Tuple

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ._shoal import Scenario, Simulation, SimulationError

#: Amplitude range of the action, m (the gait encoding's default bounds).
MAX_AMPLITUDE = 0.7
#: The default pacemaker's angular frequency, rad/s, and unactuated warm-up, s.
OMEGA = 90.0
WARMUP_S = 0.7
DT = 0.001
#: Bounds of the observation: wide enough for any run the guard lets go on (sensors up to
#: 10 km, sides up to 100 m, speeds up to 100 m/s), finite so that agents can normalise.
OBS_LOW = np.array([0, 0, 0, 0, 0, -100, -100, -1, -1, -1, -1], dtype=np.float32)
OBS_HIGH = np.array([1e4, 1e4, 100, 100, 100, 100, 100, 1, 1, 1, 1], dtype=np.float32)


def _scenario(environment: str, center, heading: float, source) -> Scenario:
    cx, cy = (float(v) for v in center)
    sx, sy = (float(v) for v in source)
    return Scenario.from_ron(
        f"""(
    description: "shoal.gym SwimmerEnv",
    environment: {environment},
    swimmer: Triangle(control: OpenLoop(amplitude_left: 0.0, amplitude_right: 0.0, phase_left: 0.0, phase_right: 0.0)),
    source: ({sx!r}, {sy!r}),
    starts: List([(center: ({cx!r}, {cy!r}), heading: {float(heading)!r})]),
    duration: 1000000.0,
    step: (dt: {DT!r}, velocity_iterations: 1, position_iterations: 1),
    seed: 0,
)""",
        "shoal.gym",
    )


class SwimmerEnv(gym.Env):
    """The paper's triangle as a Gymnasium environment (see the module's documentation).

    Args:
        task: ``"forward"`` or ``"chemotaxis"``.
        environment: the environment as RON (default ``"OpenWater()"``, the reduced one).
        steps_per_action: physics steps (1 ms) per env step.
        max_episode_steps: env steps before truncation.
        render_mode: ``None`` or ``"rgb_array"`` (an ``(H, W, 3) uint8`` frame; no display).
        render_size: ``(width, height)`` of frames, px; ``render_view``: their width, m.
        ctrl_cost: weight of ``- sum(action**2)`` in the reward (0 by default).
        start_distance: range of the start's distance to the source, m (chemotaxis).
        arrive_distance: distance to the source that ends a chemotaxis episode, m.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        task: str = "forward",
        environment: str = "OpenWater()",
        steps_per_action: int = 40,
        max_episode_steps: int = 250,
        render_mode: Optional[str] = None,
        render_size: Tuple[int, int] = (240, 240),
        render_view: float = 8.0,
        ctrl_cost: float = 0.0,
        start_distance: Tuple[float, float] = (3.0, 6.0),
        arrive_distance: float = 1.0,
    ) -> None:
        if task not in ("forward", "chemotaxis"):
            raise ValueError(f"task = {task!r}: must be 'forward' or 'chemotaxis'")
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode = {render_mode!r}: must be None or 'rgb_array'")
        if steps_per_action < 1 or max_episode_steps < 1:
            raise ValueError("steps_per_action and max_episode_steps must be at least 1")
        self.task = task
        self.environment = environment
        self.steps_per_action = int(steps_per_action)
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.render_size = render_size
        self.render_view = render_view
        self.ctrl_cost = ctrl_cost
        self.start_distance = start_distance
        self.arrive_distance = arrive_distance
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        # Check the environment text once, here, rather than at the first reset.
        _scenario(environment, (0.0, 0.0), 0.0, (10.0, 0.0))
        self._sim: Optional[Simulation] = None
        self._t = 0
        self._goal_heading = 0.0

    def _observation(self) -> np.ndarray:
        sim = self._sim
        pose = sim.pose
        h = pose.heading
        vx, vy = sim.center_velocity
        c, s = math.cos(h), math.sin(h)
        sx, sy = sim.source
        goal = math.atan2(sy - pose.center[1], sx - pose.center[0])
        rel = h - goal
        phase = OMEGA * sim.time
        lengths = sim.edge_lengths()
        obs = np.array(
            [
                *sim.sensors,
                *lengths[:3],
                vx * c + vy * s,
                -vx * s + vy * c,
                math.cos(rel),
                math.sin(rel),
                math.sin(phase),
                math.cos(phase),
            ],
            dtype=np.float32,
        )
        # Clipped into the space (a run escaping these bounds is stopped by the guard first).
        return np.clip(obs, OBS_LOW, OBS_HIGH)

    def _distance(self) -> float:
        (x, y), (sx, sy) = self._sim.pose.center, self._sim.source
        return math.hypot(sx - x, sy - y)

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[np.ndarray, Dict[str, Any]]:
        super().reset(seed=seed)
        rng = self.np_random
        heading = float(rng.uniform(-math.pi, math.pi))
        if self.task == "forward":
            center = (0.0, 0.0)
            source = (50.0 * math.cos(heading), 50.0 * math.sin(heading))
        else:
            d = float(rng.uniform(*self.start_distance))
            bearing = float(rng.uniform(-math.pi, math.pi))
            center = (d * math.cos(bearing), d * math.sin(bearing))
            source = (0.0, 0.0)
        self._start_heading = heading
        self._sim = _scenario(self.environment, center, heading, source).simulation(0)
        self._sim.step(round(WARMUP_S / DT))
        self._t = 0
        return self._observation(), {"distance": self._distance(), "time": self._sim.time}

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        amp = 0.5 * MAX_AMPLITUDE * (a[:2] + 1.0)
        phase = math.pi * a[2:]
        self._sim.set_drive([(float(amp[0]), float(phase[0])), (float(amp[1]), float(phase[1]))])
        before = self._sim.pose.center
        d_before = self._distance()
        info: Dict[str, Any] = {}
        try:
            self._sim.step(self.steps_per_action)
        except SimulationError as e:
            # The run stopped (unstable or past a limit): end the episode, say why.
            self._t += 1
            info["failed"] = str(e)
            return np.zeros(11, dtype=np.float32), 0.0, True, False, info
        self._t += 1
        after = self._sim.pose.center
        if self.task == "forward":
            h = self._start_heading
            reward = (after[0] - before[0]) * math.cos(h) + (after[1] - before[1]) * math.sin(h)
            terminated = False
        else:
            reward = d_before - self._distance()
            terminated = self._distance() < self.arrive_distance
        reward -= self.ctrl_cost * float(np.sum(a * a))
        truncated = self._t >= self.max_episode_steps and not terminated
        info.update(distance=self._distance(), time=self._sim.time)
        return self._observation(), float(reward), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array" or self._sim is None:
            return None
        w, h = self.render_size
        return self._sim.frame(width=w, height=h, view=self.render_view)

    @property
    def simulation(self) -> Optional[Simulation]:
        """The running simulation (positions, velocities, frames), or None before ``reset``."""
        return self._sim


def register_envs() -> None:
    """Registers ``shoal/Swimmer-v0`` and ``shoal/SwimmerChemotaxis-v0`` (idempotent)."""
    for env_id, kwargs in (
        ("shoal/Swimmer-v0", {"task": "forward", "max_episode_steps": 250}),
        ("shoal/SwimmerChemotaxis-v0", {"task": "chemotaxis", "max_episode_steps": 500}),
    ):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="shoal.gym:SwimmerEnv", kwargs=kwargs)


register_envs()
