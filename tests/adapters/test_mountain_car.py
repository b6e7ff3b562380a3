"""gymnasium's MountainCarContinuous-v0 wrapped by config with a CasADi-declared model of its dynamics."""

import numpy as np
import pytest

CONFIG = "examples/gallery/mountain_car_ttr.yaml"


@pytest.fixture(scope="module")
def env():
    pytest.importorskip("casadi")
    import ttr_adapters

    return ttr_adapters.make(CONFIG)


def test_reward_is_scaled_minus_ttr(env):
    """Intermediate rewards are -0.01 phi and the original reward is kept in info."""
    env.reset(seed=1)
    _, reward, terminated, _, info = env.step(np.array([0.3], dtype=np.float32))
    assert not terminated
    assert reward == pytest.approx(-0.01 * info["ttr"])
    assert info["reward_original"] == pytest.approx(-0.1 * 0.3**2, rel=1e-5)


@pytest.mark.parametrize("seed", [0, 3])
def test_ttr_greedy_policy_reaches_goal_in_phi_steps(env, seed):
    """Following the TTR downhill reaches the goal in phi(s0) steps (+-3): model, goal and env agree."""
    obs, _ = env.reset(seed=seed)
    phi = env.get_wrapper_attr("ttr")
    predicted = float(phi(obs.astype(float)))
    base = env.unwrapped
    for step in range(1, 400):  # noqa: B007 (step is read after the loop)
        p, v = base.state
        candidates = []
        for u in (-1.0, 1.0):  # the env's own update, one step ahead
            v2 = np.clip(v + 0.0015 * u - 0.0025 * np.cos(3 * p), -0.07, 0.07)
            candidates.append((float(phi(np.array([np.clip(p + v2, -1.2, 0.6), v2]))), u))
        _, reward, terminated, truncated, _ = env.step(np.array([min(candidates)[1]], dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and reward == 100.0
    assert abs(step - predicted) <= 3


def test_unwrapped_env_passes_check_env():
    """The underlying env passes gymnasium's checker (the wrapper is tested separately above)."""
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env

    check_env(gym.make("MountainCarContinuous-v0").unwrapped, skip_render_check=True)
