"""The gallery: third-party envs wrapped by a config file alone, rewarded as their TTR says."""

import numpy as np
import pytest

import ttr_adapters


def test_pendulum_wraps_from_its_yaml_and_rewards_the_progress():
    """Pendulum-v1 from examples/gallery/pendulum_ttr.yaml: reward = env reward + phi(s) - phi(s') at env.state."""
    pytest.importorskip("casadi")
    env = ttr_adapters.make("examples/gallery/pendulum_ttr.yaml")
    env.action_space.seed(0)
    env.reset(seed=0)
    phi = env.get_wrapper_attr("ttr")
    for _ in range(20):
        before = np.array(env.unwrapped.state, dtype=float)
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        after = np.array(env.unwrapped.state, dtype=float)
        assert reward == pytest.approx(info["reward_original"] + phi(before) - phi(after), abs=1e-9)
        assert info["ttr"] == pytest.approx(phi(after))
    upright, hanging = phi(np.array([0.0, 0.0])), phi(np.array([np.pi, 0.0]))
    assert upright == 0.0 and hanging > 1.0  # hanging down is the farthest from the goal
