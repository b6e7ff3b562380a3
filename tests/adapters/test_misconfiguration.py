"""Misconfigurations are caught when the env is wrapped (or at the first episode's end), with one clear error."""

import dataclasses
import warnings

import gymnasium as gym
import numpy as np
import pytest
import yaml

import ttr_tasks  # noqa: F401
from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector, make
from ttr_core.errors import ConfigError, ConfigWarning
from ttr_core.pipeline import TTRProblem

POINT = "examples/point_ttr.yaml"


def point_config(**changes):
    cfg = yaml.safe_load(open(POINT))
    cfg.update(changes)
    return cfg


def run_one_episode(env):
    env.reset(seed=0)
    for _ in range(100):
        *_, terminated, truncated, info = env.step(np.array([1.0, 1.0], dtype=np.float32))
        if np.any(terminated) or np.any(truncated):
            return info
    raise AssertionError("the episode did not end")


def test_misspelt_event_key_warns_at_the_first_episode_end_naming_the_keys():
    """A goal key that never appears in info warns once, naming it and the keys that were there."""
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"),
                    point_config(goal_detection={"source": "info", "key": "is_sucess"}))
    with pytest.warns(ConfigWarning, match=r"goal_detection.key 'is_sucess'.*\['collision', 'is_success'"):
        run_one_episode(env)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConfigWarning)
        run_one_episode(env)  # once only


def test_misspelt_event_key_is_an_error_in_strict_mode():
    """With strict: true the same key raises ConfigError naming the field."""
    envs = TTRRewardVector(gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=2),
                           point_config(collision_detection={"source": "info", "key": "colision"}, strict=True))
    with pytest.raises(ConfigError, match="collision_detection.key 'colision'") as info:
        run_one_episode(envs)
    assert info.value.field == "collision_detection.key"


def test_misspelt_transform_parameter_names_the_field_and_the_valid_ones():
    """transform.params.scael raises naming the field, the closest name and the valid parameters."""
    with pytest.raises(ConfigError, match=r"transform.params.scael: .*did you mean 'scale'.*'outside_value'"):
        TTRRewardFunction(point_config(transform={"name": "ttr", "params": {"scael": 1.0}}))


def test_numeric_strings_are_numbers_in_yaml_and_in_dicts(tmp_path):
    """scale: 1e-3 in a YAML file (PyYAML would read a string) and '1e-3' in a dict are the number 0.001."""
    text = open(POINT).read().replace("params: {scale: 1.0}", "params: {scale: 1e-3}")
    assert "1e-3" in text
    path = tmp_path / "point.yaml"
    path.write_text(text)
    assert TTRRewardFunction(path).transform.scale == 0.001
    cfg = point_config(transform={"name": "ttr", "params": {"scale": "1e-3"}})
    assert TTRRewardFunction(cfg).transform.scale == 0.001
    with pytest.raises(ConfigError, match="transform.params.scale"):
        TTRRewardFunction(point_config(transform={"name": "ttr", "params": {"scale": "a lot"}}))


@pytest.mark.parametrize("vector", [False, True])
def test_state_indices_beyond_the_observation_fail_when_wrapped(vector):
    """state.indices [0, 5] on a 2-D observation raises at wrap time, naming the field and the shape."""
    cfg = point_config(state={"source": "obs", "indices": [0, 5]})
    with pytest.raises(ConfigError, match=r"state.indices: index 5 is beyond the observation of shape \(2,\)"):
        if vector:
            TTRRewardVector(gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=2), cfg)
        else:
            TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), cfg)


def test_state_indices_are_checked_by_the_sb3_wrapper_too():
    """VecTTRReward checks state.indices against the VecEnv's observation space."""
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import DummyVecEnv

    from ttr_adapters.sb3 import VecTTRReward

    venv = DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")])
    with pytest.raises(ConfigError, match="state.indices"):
        VecTTRReward(venv, point_config(state={"source": "obs", "indices": [2]}))


def test_make_hands_ttr_to_the_wrapper_not_to_the_env(tmp_path):
    """ttr_adapters.make(cfg, ttr=path) pins the TTR on the wrapper; the env's constructor never sees it."""
    path = TTRProblem.from_config(POINT).solve_cached()[0].save(tmp_path / "point.npz")
    env = make(POINT, ttr=str(path))
    assert env.ttr.content_hash == TTRProblem.from_config(POINT).solve_cached()[0].content_hash


@pytest.mark.parametrize(("change", "part"), [
    ({"goal": {"type": "ball", "center": [0.5, 0.6], "radius": 0.15}}, "goal"),
    ({"grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [31, 31]}}, "grid"),
    ({"model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 2.0}}}, "model"),
    ({"obstacles": [{"type": "box", "lower": [0.0, 0.0], "upper": [0.1, 0.1]}]}, "obstacles"),
])
def test_pinned_ttr_that_does_not_match_the_config_names_what_differs(tmp_path, change, part):
    """A pinned artifact solved for another goal, grid, model or obstacles raises naming that part."""
    path = TTRProblem.from_config(POINT).solve_cached()[0].save(tmp_path / "point.npz")
    with pytest.raises(ConfigError, match=rf"ttr: the pinned TTR was not solved for this config's problem; {part}:"):
        TTRRewardFunction(point_config(**change), ttr=str(path))


def test_pinned_ttr_of_another_dimension_is_refused():
    """A 3-D TTR pinned on a 2-D config is refused at construction, naming the dimensions."""
    problem = TTRProblem.from_config("examples/dubins.yaml")
    small = dataclasses.replace(problem, grid=dataclasses.replace(problem.grid, shape=(9, 9, 8)))
    with pytest.raises(ConfigError, match="state dimension: the TTR has 3, the config's model 2"):
        TTRRewardFunction(POINT, ttr=small.solve())
