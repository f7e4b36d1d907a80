"""The Gymnasium environments: the checker, seeded reproducibility, vector envs."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import shoal.gym
from shoal.gym import SwimmerEnv

# Drag instead of particle water where the physics of the water is not what is tested.
FAST = dict(environment="Drag(density: 1.0)", max_episode_steps=15)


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
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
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
    rest = sum(env.step(np.array([-1, -1, 0, 0], np.float32))[1] for _ in range(5))
    # Both sides in phase at full amplitude: the paper's forward gait.
    stroke = sum(env.step(np.array([1, 1, 0, 0], np.float32))[1] for _ in range(10))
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
    actions = np.array([[1, 1, 0, 0], [1, -1, 0.5, 0]], dtype=np.float32)
    for _ in range(3):
        obs, rew, term, trunc, _ = venv.step(actions)
    venv.close()
    for i, seed in enumerate([1, 2]):
        env = make()
        env.reset(seed=seed)
        for _ in range(3):
            o, r, *_ = env.step(actions[i])
        assert o.tobytes() == obs[i].tobytes() and r == rew[i]
