"""The Gymnasium environments: the checker, seeded reproducibility, vector envs, bodies of
other sizes in the fixed masked spaces."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import shoal
import shoal.gym
from shoal.gym import SwimmerEnv

# Drag instead of particle water where the physics of the water is not what is tested.
FAST = dict(environment="Drag(density: 1.0)", max_episode_steps=15)
E = shoal.gym.MAX_ACTUATED_EDGES

# A square of two triangles, sides 2 m: the bottom and right sides actuated, sensors on the
# two left corners (a 4-vertex body with 2 actuated edges, 2 sensors, 5 edges).
SQUARE = """SoftBody(
    body: (
        vertices: [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
        triangles: [(0, 1, 2), (0, 2, 3)],
        edges: [
            (a: 0, b: 1, frequency_hz: 100.0, damping_ratio: 1.0, actuated: true),
            (a: 1, b: 2, frequency_hz: 100.0, damping_ratio: 1.0, actuated: true),
            (a: 2, b: 3, frequency_hz: 10.0, damping_ratio: 1.0),
            (a: 3, b: 0, frequency_hz: 10.0, damping_ratio: 1.0),
            (a: 0, b: 2, frequency_hz: 10.0, damping_ratio: 1.0),
        ],
        sensors: [0, 3],
        front: 1,
    ),
    controller: Oscillators(edges: [(amplitude: 0.3, phase: 0.0), (amplitude: 0.3, phase: 1.0)]),
)"""


def triangle_action(al, ar, pl, pr):
    """The triangle's stroke (left, right) in the padded action: the rest is ignored."""
    a = np.zeros(2 * E, dtype=np.float32)
    a[[0, 1, E, E + 1]] = al, ar, pl, pr
    return a


def test_check_env_in_the_reduced_environment():
    env = gym.make("shoal/Swimmer-v0", render_mode="rgb_array", max_episode_steps=5)
    check_env(env.unwrapped)
    frame = env.unwrapped.render()
    assert frame.shape == (240, 240, 3) and frame.dtype == np.uint8


def test_check_env_chemotaxis():
    check_env(SwimmerEnv(task="chemotaxis", render_mode="rgb_array", **FAST))


def episode(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(steps):
        action = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
        obs, r, term, trunc, info = env.step(action)
        out.append(np.append(obs, [r, term, trunc]))
        if term or trunc:
            break
    return np.concatenate(out)


def test_a_seeded_episode_is_reproducible():
    a = episode(gym.make("shoal/Swimmer-v0"), seed=4, steps=6)
    b = episode(gym.make("shoal/Swimmer-v0"), seed=4, steps=6)
    c = episode(gym.make("shoal/Swimmer-v0"), seed=5, steps=6)
    assert a.tobytes() == b.tobytes()
    assert a.shape == c.shape and not np.array_equal(a, c)


def test_rewards_follow_the_task():
    env = SwimmerEnv(**FAST)
    env.reset(seed=0)
    # No stroke: no progress (to within the drift of settling springs).
    rest = sum(env.step(triangle_action(-1, -1, 0, 0))[1] for _ in range(5))
    # Both sides in phase at full amplitude: the paper's forward gait.
    stroke = sum(env.step(triangle_action(1, 1, 0, 0))[1] for _ in range(10))
    assert abs(rest) < 1e-3 and stroke > 10 * abs(rest) + 1e-3, (rest, stroke)
    # Truncated after max_episode_steps.
    assert env.step(env.action_space.sample())[3]


@pytest.mark.parametrize("vector", [gym.vector.SyncVectorEnv, gym.vector.AsyncVectorEnv])
def test_vector_envs_match_single_envs(vector):
    def make():
        return SwimmerEnv(**FAST)

    # Physics already ran in this process: a forked worker (AsyncVectorEnv's default on Linux)
    # must not wait on this process's thread pool, whose threads it does not have.
    make().reset(seed=0)
    venv = vector([make, make])
    obs, _ = venv.reset(seed=[1, 2])
    actions = np.stack([triangle_action(1, 1, 0, 0), triangle_action(1, -1, 0.5, 0)])
    for _ in range(3):
        obs, rew, term, trunc, _ = venv.step(actions)
    venv.close()
    for i, seed in enumerate([1, 2]):
        env = make()
        env.reset(seed=seed)
        for _ in range(3):
            o, r, *_ = env.step(actions[i])
        assert o.tobytes() == obs[i].tobytes() and r == rew[i]


def test_the_triangle_fills_two_slots_of_the_padded_spaces():
    env = SwimmerEnv(**FAST)
    S = shoal.gym.MAX_SENSORS
    assert env.action_space.shape == (2 * E,)
    assert env.observation_space.shape == (S + E + 6,)
    obs, info = env.reset(seed=3)
    am, om = info["action_mask"], info["observation_mask"]
    assert am.dtype == bool and am.sum() == 4 and am[[0, 1, E, E + 1]].all()
    assert om.sum() == 2 + 2 + 6 and om[[0, 1, S, S + 1]].all() and om[-6:].all()
    # Padding reads 0; the body's entries are its sensor distances and side lengths.
    assert (obs[~om] == 0).all()
    sim = env.simulation
    assert np.allclose(obs[:2], sim.sensors) and np.allclose(obs[S : S + 2], sim.edge_lengths()[:2])
    assert np.array_equal(env.step(env.action_space.sample())[4]["action_mask"], am)


def test_open_loop_swimmer_describes_the_body_the_env_drives():
    sq = shoal.open_loop_swimmer(SQUARE)
    assert (sq.kind, sq.actuated_edges, sq.sensors) == ("SoftBody", 2, 2)
    # Base rest lengths default to the built lengths (the 2 m sides); the default rhythm.
    assert sq.base_lengths == [2.0, 2.0]
    assert sq.angular_frequency == 90.0 and abs(sq.start_time - 0.7) < 1e-6
    # The controller given is replaced by zero drives; the body is kept.
    again = shoal.open_loop_swimmer(sq.ron)
    assert "amplitude: 0.0" in sq.ron and again.ron == sq.ron
    tri = shoal.open_loop_swimmer("Triangle(control: Chemotaxis(SwimmerB))")
    assert (tri.kind, tri.base_lengths) == ("Triangle", [2.0, 2.0]) and "OpenLoop" in tri.ron


def test_check_env_with_a_four_vertex_soft_body():
    env = SwimmerEnv(swimmer=SQUARE, render_mode="rgb_array", **FAST)
    assert env.body.kind == "SoftBody"
    assert (env.body.actuated_edges, env.body.sensors) == (2, 2)
    check_env(env)
    # The chemotaxis task with the body taken from a scenario.
    scenario = shoal.Scenario.from_ron(
        f"(environment: NoFluid, swimmer: {SQUARE}, starts: List([(center: (0.0, 0.0))]), duration: 1.0)"
    )
    check_env(SwimmerEnv(task="chemotaxis", swimmer=scenario, **FAST))


def decoded_body():
    """A 5-vertex body of `BodyAndOscillators`: the first of a fixed sequence of random genomes
    that decodes to a body (many genomes make bodies a run refuses)."""
    enc = shoal.Encoding.from_ron("BodyAndOscillators(body: (vertices: 5, sensors: [0, 2]))")
    rng = np.random.default_rng(0)
    for _ in range(50):
        g = enc.lower + rng.uniform(size=len(enc)) * (enc.upper - enc.lower)
        try:
            return enc.decode(g)
        except shoal.SpecError:
            continue
    raise AssertionError("no genome of 50 decodes")


def test_check_env_and_reproducible_episodes_with_a_decoded_five_vertex_body():
    text = decoded_body()
    env = SwimmerEnv(swimmer=text, **FAST)
    k = env.body.actuated_edges
    assert env.body.sensors == 2 and 2 < k <= E
    check_env(env)
    a = episode(SwimmerEnv(swimmer=text, **FAST), seed=8, steps=6)
    b = episode(SwimmerEnv(swimmer=text, **FAST), seed=8, steps=6)
    assert a.tobytes() == b.tobytes()
    obs, info = env.reset(seed=0)
    assert info["action_mask"].sum() == 2 * k and info["observation_mask"].sum() == 2 + k + 6


def test_padded_actions_are_ignored_and_strokes_act():
    def run(action, steps=10):
        env = SwimmerEnv(swimmer=SQUARE, **FAST)
        env.reset(seed=2)
        out = [env.step(action) for _ in range(steps)]
        return env, np.stack([o for o, *_ in out]), np.array([r for _, r, *_ in out])

    rng = np.random.default_rng(1)
    action = np.zeros(2 * E, dtype=np.float32)
    action[[0, 1, E, E + 1]] = 1.0, 1.0, 0.0, 0.5
    noisy = action.copy()
    pad = np.ones(2 * E, dtype=bool)
    pad[[0, 1, E, E + 1]] = False
    noisy[pad] = rng.uniform(-1, 1, pad.sum())
    env, obs, rew = run(action)
    _, obs2, rew2 = run(noisy)
    assert obs.tobytes() == obs2.tobytes() and rew.tobytes() == rew2.tobytes()
    # Full amplitude is 0.35 of the 2 m base, a swing of 1.4 m peak to peak. The 100 Hz
    # springs follow the 14 Hz stroke to within a few % (a critically damped spring passes
    # 1 / (1 + (90/628)^2) = 98 % of it) and ten samples 3.6 rad of phase apart come within a
    # few % of the peaks: ask for 80 % of the swing (measured: 97 %). Zero amplitude: none.
    S = env.max_sensors
    swing = np.ptp(obs[:, S : S + 2], axis=0)
    assert (swing > 0.8 * 2 * 0.35 * 2.0).all(), swing
    rest = action.copy()
    rest[[0, 1]] = -1.0
    _, obs3, _ = run(rest)
    assert (np.ptp(obs3[:, S : S + 2], axis=0) < 0.05 * 0.35 * 2.0).all()


def test_bodies_too_large_or_not_drivable_are_refused():
    with pytest.raises(ValueError, match=r"2 actuated edges.*max_actuated_edges = 1"):
        SwimmerEnv(swimmer=SQUARE, max_actuated_edges=1, **FAST)
    with pytest.raises(ValueError, match=r"2 sensors.*max_sensors = 1"):
        SwimmerEnv(swimmer=SQUARE, max_sensors=1, **FAST)
    with pytest.raises(ValueError, match=r"max_actuated_edges = 0"):
        SwimmerEnv(max_actuated_edges=0, **FAST)
    with pytest.raises(ValueError, match="Jet"):
        SwimmerEnv(swimmer="Jet()", **FAST)
    # Unreadable text and a body a run refuses: ScenarioError naming the place and field.
    with pytest.raises(shoal.ScenarioError, match=r"swimmer:1:"):
        SwimmerEnv(swimmer="SoftBody(body: 3)", **FAST)
    with pytest.raises(shoal.ScenarioError, match="sensors"):
        SwimmerEnv(swimmer=SQUARE.replace("sensors: [0, 3]", "sensors: [0, 9]"), **FAST)


def test_bodies_of_different_sizes_share_one_vector_env():
    def make(swimmer):
        return lambda: SwimmerEnv(swimmer=swimmer, **FAST)

    venv = gym.vector.SyncVectorEnv([make(None), make(SQUARE)])
    obs, info = venv.reset(seed=[1, 2])
    assert info["action_mask"].shape == (2, 2 * E)
    assert info["action_mask"].sum(axis=1).tolist() == [4, 4]
    actions = np.stack([triangle_action(1, 1, 0, 0), triangle_action(0.5, 1, 0, 1)])
    for _ in range(3):
        obs, rew, *_ = venv.step(actions)
    venv.close()
    for i, (swimmer, seed) in enumerate([(None, 1), (SQUARE, 2)]):
        env = make(swimmer)()
        env.reset(seed=seed)
        for _ in range(3):
            o, r, *_ = env.step(actions[i])
        assert o.tobytes() == obs[i].tobytes() and r == rew[i]
