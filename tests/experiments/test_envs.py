"""The experiment's env stack: rescaled actions and the scale_to_goal rule."""

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from ttr_experiments.config import RewardSpec, TaskSpec  # noqa: E402
from ttr_experiments.envs import VecRescaleAction, base_vec_env, start_potential  # noqa: E402

CAR = TaskSpec(env="batched_car", ttr_config="examples/car_ttr.yaml", n_envs=4)


def test_rescaled_actions_cover_the_env_box():
    """-1, 0 and +1 map to the low end, the middle and the high end of the env's action box."""
    venv = base_vec_env(CAR, 3)
    assert isinstance(venv, VecRescaleAction)
    assert venv.action_space.low.tolist() == [-1.0, -1.0] and venv.action_space.high.tolist() == [1.0, 1.0]
    venv.reset()
    sent = []
    inner_step = venv.venv.step_async
    venv.venv.step_async = lambda actions: (sent.append(np.array(actions)), inner_step(actions))
    venv.step(np.array([[-1.0, -1.0], [0.0, 0.0], [1.0, 1.0]], dtype=np.float32))
    np.testing.assert_allclose(sent[0], [[0.0, -1.0], [0.5, 0.0], [1.0, 1.0]])


def test_start_potential_is_the_mean_distance_over_start_states():
    """For a distance transform, the start potential is the mean distance of seeded start states to the target."""
    reward = RewardSpec(transform="distance", params={"target": [4.0, 4.0, 0.75], "weights": [1, 1, 0]})
    value = start_potential(CAR, reward, 0.99, samples=64)
    venv = base_vec_env(CAR, 32)
    states = []
    for k in range(2):
        venv.seed(12_345 + 32 * k)
        states.append(venv.reset()[:, :2])
    expected = np.mean(np.hypot(*(np.concatenate(states) - [4.0, 4.0]).T))
    assert value == pytest.approx(expected, rel=1e-5)
    assert 7.0 < value < 9.5  # start area (|x| <= 1, -4 <= y <= -3) to (4, 4)
