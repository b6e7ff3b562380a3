"""The reward a run trains with: the scale_to_goal rule, the tuned factor, and scale_goal_reward."""

import pytest

pytest.importorskip("stable_baselines3")

from ttr_core.errors import ConfigError  # noqa: E402
from ttr_experiments import load_experiment  # noqa: E402
from ttr_experiments.config import RunSpec  # noqa: E402
from ttr_experiments.envs import start_potential, training_vec_env  # noqa: E402
from ttr_experiments.training import run_reward  # noqa: E402

PROGRESS = {"transform": "progress", "params": {"dt": 0.1, "margin": 0.5}, "scale_to_goal": True}


def _config(**rewards: dict) -> object:
    return load_experiment({
        "name": "x", "total_steps": 10, "eval_every": 5,
        "tasks": {"car": {"env": "batched_car", "ttr_config": "examples/car_ttr.yaml", "n_envs": 2}},
        "rewards": rewards, "algorithms": {"PPO": {}},
    })  # fmt: skip


def test_the_tuned_factor_multiplies_the_goal_reward_only_where_asked():
    """scale_to_goal sets scale = 1000 / mean phi over the start states; the factor multiplies the scale, and with
    scale_goal_reward the goal reward as well, so the goal pays in proportion to the progress at every factor."""
    config = _config(plain=PROGRESS, tied={**PROGRESS, "scale_goal_reward": True})
    mean_phi = start_potential(config.tasks["car"], config.rewards["plain"], config.gamma)
    for factor in (1.0, 5.0):
        plain, plain_scale = run_reward(config, RunSpec("car", "plain", "PPO", 0, 10, scale_factor=factor))
        tied, tied_scale = run_reward(config, RunSpec("car", "tied", "PPO", 0, 10, scale_factor=factor))
        assert plain_scale == pytest.approx(factor * 1000.0 / mean_phi)
        assert tied_scale == pytest.approx(plain_scale)
        assert "goal_reward" not in plain.params  # the env's own +1000
        assert tied.params["goal_reward"] == pytest.approx(1000.0 * factor)
        assert tied.params["goal_reward"] / tied_scale == pytest.approx(mean_phi)  # the same ratio at every factor
    assert "goal_reward" not in config.rewards["tied"].params  # the config's own entry is left as it was


def test_the_training_env_pays_the_tuned_goal_reward():
    """The run's vec env is built with the tuned goal reward: its transform carries 5000 at factor 5."""
    config = _config(tied={**PROGRESS, "params": {**PROGRESS["params"], "goal_reward": 1000.0},
                           "scale_goal_reward": True})
    reward, scale = run_reward(config, RunSpec("car", "tied", "PPO", 0, 10, scale_factor=5.0))
    venv = training_vec_env(config.tasks["car"], reward, 2, 0, config.gamma, scale)
    try:
        transform = venv.reward_fn.transform
        assert transform.goal_reward == pytest.approx(5000.0)
        assert transform.scale == pytest.approx(scale)
    finally:
        venv.close()


def test_a_goal_reward_that_follows_no_scale_is_refused():
    """scale_goal_reward on a reward without a scale names the field and how to fix it."""
    with pytest.raises(ConfigError, match="scale_goal_reward.*scale_to_goal: true or a params.scale"):
        _config(bare={"transform": "progress", "scale_goal_reward": True})
