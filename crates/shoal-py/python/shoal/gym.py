"""Gymnasium environments of shoal's swimmers: the paper's triangle, or any soft body.

``import shoal.gym`` registers:

- ``shoal/Swimmer-v0``: swim forwards. Reward: progress along the start heading, m per env step.
- ``shoal/SwimmerChemotaxis-v0``: reach the gradient source from a random start 3-6 m away.
  Reward: the decrease of the distance to the source, m per env step; terminated within 1 m.

(or ``gymnasium.make("shoal.gym:shoal/Swimmer-v0")`` imports it for you.)

The swimmer is the paper's triangle unless ``swimmer=`` gives another: a ``Triangle(...)`` or
``SoftBody(...)`` swimmer as RON text (a scenario's ``swimmer:`` field, ``Encoding.decode``'s
output) or a ``Scenario`` (its swimmer is taken). Its controller is replaced: the env drives
every actuated edge itself (``shoal.open_loop_swimmer``).

Both run the swimmer in the reduced environment (``OpenWater()``, a patch of particle water that
follows the swimmer) unless ``environment=`` gives another (RON, e.g. ``"Drag(density: 1.0)"``
for a fast particle-free stand-in). One env step is ``steps_per_action`` physics steps of
1 ms (40 by default: 0.04 s, as MuJoCo's Swimmer). ``reset`` runs the swimmer's unactuated
warm-up (its rhythm's ``start_time``, 0.7 s by default) so that every action acts. An episode
is truncated after ``max_episode_steps`` env steps.

Fixed spaces for bodies of any size: ``E = max_actuated_edges`` (16 by default) and
``S = max_sensors`` (16 by default) slots; a body fills the first ``k <= E`` edge slots (its
actuated edges in edge order; the triangle: left, right) and the first ``m <= S`` sensor slots
(its sensors in order; the triangle: back-left, back-right). Unused slots read 0 and their
actions are ignored. A body with more actuated edges or sensors than slots is refused
(``ValueError``). ``info["action_mask"]`` and ``info["observation_mask"]`` (bool arrays, in
every ``reset`` and ``step`` info; also ``env.action_mask``, ``env.observation_mask``) say
which entries are the body's.

Action, ``Box(-1, 1, (2E,))``: the stroke of each actuated edge, held for the env step:
``[amplitude_0 .. amplitude_{E-1}, phase_0 .. phase_{E-1}]``, amplitude = 0.175 (a + 1) times
the edge's base rest length (0 to 0.35 of it; the triangle's 2 m sides: 0 to 0.7 m), phase =
pi a rad, on the swimmer's shared pacemaker (90 rad/s by default): rest length = base +
amplitude sin(omega t + phase).

Observation, ``Box(low, high, (S + E + 6,), float32)``:

=============  ==============================================================  =====
0 .. S-1       sensor readings: distance of each sensor vertex to the source     m
S .. S+E-1     lengths of the actuated edges                                     m
S+E, S+E+1     centroid velocity in the body frame: forward, leftward            m/s
S+E+2, +3      cos, sin of the heading relative to the goal direction (the       -
               source; for ``Swimmer-v0``, whose source is a beacon 50 m ahead,
               the start heading)
S+E+4, +5      sin, cos of the pacemaker phase (omega t rad)                     -
=============  ==============================================================  =====
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Tuple, Union

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ._shoal import OpenLoopSwimmer, Scenario, Simulation, SimulationError, open_loop_swimmer

#: Largest stroke amplitude of an action, as a fraction of the edge's base rest length (the
#: triangle's 0.7 m of its 2 m sides: the gait encoding's default bound).
MAX_AMPLITUDE_FRACTION = 0.35
DT = 0.001
#: Default slots for actuated edges and sensors.
MAX_ACTUATED_EDGES = 16
MAX_SENSORS = 16
#: The paper's triangle, driven open loop.
TRIANGLE = "Triangle(control: OpenLoop(amplitude_left: 0.0, amplitude_right: 0.0, phase_left: 0.0, phase_right: 0.0))"
# Bounds of the observation: wide enough for any run the guard lets go on (sensors up to
# 10 km, edges up to 100 m, speeds up to 100 m/s), finite so that agents can normalise.
SENSOR_HIGH, LENGTH_HIGH, SPEED_HIGH = 1e4, 100.0, 100.0


def observation_bounds(max_actuated_edges: int, max_sensors: int) -> Tuple[np.ndarray, np.ndarray]:
    """``(low, high)`` of the observation for these slot counts (float32)."""
    low = np.concatenate(
        [np.zeros(max_sensors + max_actuated_edges), [-SPEED_HIGH] * 2, [-1.0] * 4]
    ).astype(np.float32)
    high = np.concatenate(
        [[SENSOR_HIGH] * max_sensors, [LENGTH_HIGH] * max_actuated_edges, [SPEED_HIGH] * 2, [1.0] * 4]
    ).astype(np.float32)
    return low, high


def _scenario(environment: str, swimmer: str, center, heading: float, source) -> Scenario:
    cx, cy = (float(v) for v in center)
    sx, sy = (float(v) for v in source)
    return Scenario.from_ron(
        f"""(
    description: "shoal.gym SwimmerEnv",
    environment: {environment},
    swimmer: {swimmer},
    source: ({sx!r}, {sy!r}),
    starts: List([(center: ({cx!r}, {cy!r}), heading: {float(heading)!r})]),
    duration: 1000000.0,
    step: (dt: {DT!r}, velocity_iterations: 1, position_iterations: 1),
    seed: 0,
)""",
        "shoal.gym",
    )


class SwimmerEnv(gym.Env):
    """A triangle or soft body as a Gymnasium environment (see the module's documentation).

    Args:
        task: ``"forward"`` or ``"chemotaxis"``.
        swimmer: the body: ``None`` (the paper's triangle), a ``Triangle(...)`` or
            ``SoftBody(...)`` swimmer as RON text, or a ``Scenario`` whose swimmer to take.
        max_actuated_edges: action and observation slots for actuated edges (``E``).
        max_sensors: observation slots for sensor readings (``S``).
        environment: the environment as RON (default ``"OpenWater()"``, the reduced one).
        steps_per_action: physics steps (1 ms) per env step.
        max_episode_steps: env steps before truncation.
        render_mode: ``None`` or ``"rgb_array"`` (an ``(H, W, 3) uint8`` frame; no display).
        render_size: ``(width, height)`` of frames, px; ``render_view``: their width, m.
        ctrl_cost: weight of ``- sum(action**2)`` over the body's entries in the reward (0 by
            default).
        start_distance: range of the start's distance to the source, m (chemotaxis).
        arrive_distance: distance to the source that ends a chemotaxis episode, m.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        task: str = "forward",
        swimmer: Union[None, str, Scenario] = None,
        max_actuated_edges: int = MAX_ACTUATED_EDGES,
        max_sensors: int = MAX_SENSORS,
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
        if int(max_actuated_edges) != max_actuated_edges or max_actuated_edges < 1:
            raise ValueError(f"max_actuated_edges = {max_actuated_edges!r}: must be an integer >= 1")
        if int(max_sensors) != max_sensors or max_sensors < 0:
            raise ValueError(f"max_sensors = {max_sensors!r}: must be an integer >= 0")
        if isinstance(swimmer, Scenario):
            swimmer = swimmer.swimmer
        body = open_loop_swimmer(TRIANGLE if swimmer is None else swimmer, "swimmer")
        if body.actuated_edges > max_actuated_edges:
            raise ValueError(
                f"swimmer: {body.actuated_edges} actuated edges, more than "
                f"max_actuated_edges = {max_actuated_edges}: give a larger max_actuated_edges"
            )
        if body.sensors > max_sensors:
            raise ValueError(
                f"swimmer: {body.sensors} sensors, more than max_sensors = {max_sensors}: "
                "give a larger max_sensors"
            )
        self.task = task
        self.body: OpenLoopSwimmer = body
        self.max_actuated_edges = E = int(max_actuated_edges)
        self.max_sensors = S = int(max_sensors)
        self.environment = environment
        self.steps_per_action = int(steps_per_action)
        self.max_episode_steps = int(max_episode_steps)
        self.render_mode = render_mode
        self.render_size = render_size
        self.render_view = render_view
        self.ctrl_cost = ctrl_cost
        self.start_distance = start_distance
        self.arrive_distance = arrive_distance
        k, m = body.actuated_edges, body.sensors
        self._k, self._m = k, m
        self._base = np.asarray(body.base_lengths, dtype=np.float64)
        edges = np.arange(E) < k
        #: Which action entries drive the body (amplitudes, then phases), bool ``(2E,)``.
        self.action_mask = np.concatenate([edges, edges])
        #: Which observation entries are the body's, bool ``(S + E + 6,)``.
        self.observation_mask = np.concatenate([np.arange(S) < m, edges, np.ones(6, dtype=bool)])
        self._low, self._high = observation_bounds(E, S)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2 * E,), dtype=np.float32)
        self.observation_space = spaces.Box(self._low, self._high, dtype=np.float32)
        self._warmup_steps = round(body.start_time / DT)
        # Check the environment text once, here, rather than at the first reset.
        _scenario(environment, body.ron, (0.0, 0.0), 0.0, (10.0, 0.0))
        self._sim: Optional[Simulation] = None
        self._t = 0

    def _observation(self) -> np.ndarray:
        sim = self._sim
        pose = sim.pose
        h = pose.heading
        vx, vy = sim.center_velocity
        c, s = math.cos(h), math.sin(h)
        sx, sy = sim.source
        goal = math.atan2(sy - pose.center[1], sx - pose.center[0])
        rel = h - goal
        phase = self.body.angular_frequency * sim.time
        S, E = self.max_sensors, self.max_actuated_edges
        obs = np.zeros(S + E + 6, dtype=np.float32)
        obs[: self._m] = sim.sensors
        obs[S : S + self._k] = sim.edge_lengths()[self._actuated]
        obs[S + E :] = (
            vx * c + vy * s,
            -vx * s + vy * c,
            math.cos(rel),
            math.sin(rel),
            math.sin(phase),
            math.cos(phase),
        )
        # Clipped into the space (a run escaping these bounds is stopped by the guard first).
        return np.clip(obs, self._low, self._high)

    def _info(self, **values: Any) -> Dict[str, Any]:
        return dict(
            values, action_mask=self.action_mask.copy(), observation_mask=self.observation_mask.copy()
        )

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
        self._sim = _scenario(self.environment, self.body.ron, center, heading, source).simulation(0)
        self._actuated = np.asarray(self._sim.actuated_edges, dtype=np.intp)
        if self._warmup_steps:
            self._sim.step(self._warmup_steps)
        self._t = 0
        return self._observation(), self._info(distance=self._distance(), time=self._sim.time)

    def step(self, action):
        if self._sim is None:
            raise RuntimeError("call reset() before step()")
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action shape {a.shape}: must be {self.action_space.shape}")
        # Only the body's slots act; the padding is ignored.
        k, E = self._k, self.max_actuated_edges
        amp = 0.5 * MAX_AMPLITUDE_FRACTION * (a[:k] + 1.0) * self._base
        phase = math.pi * a[E : E + k]
        self._sim.set_drive([(float(x), float(p)) for x, p in zip(amp, phase)])
        before = self._sim.pose.center
        d_before = self._distance()
        try:
            self._sim.step(self.steps_per_action)
        except SimulationError as e:
            # The run stopped (unstable or past a limit): end the episode, say why.
            self._t += 1
            obs = np.zeros(self.observation_space.shape, dtype=np.float32)
            return obs, 0.0, True, False, self._info(failed=str(e))
        self._t += 1
        after = self._sim.pose.center
        if self.task == "forward":
            h = self._start_heading
            reward = (after[0] - before[0]) * math.cos(h) + (after[1] - before[1]) * math.sin(h)
            terminated = False
        else:
            reward = d_before - self._distance()
            terminated = self._distance() < self.arrive_distance
        reward -= self.ctrl_cost * float(np.sum(a[self.action_mask] ** 2))
        truncated = self._t >= self.max_episode_steps and not terminated
        info = self._info(distance=self._distance(), time=self._sim.time)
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
