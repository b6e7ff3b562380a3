"""A state beyond the TTR grid gets one OutsideGridWarning per wrapper, naming the dimension and the range."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
import yaml

import ttr_tasks  # noqa: F401 (registers TTRPoint-v0)
from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.grid_watch import OutsideGridWarning
from ttr_adapters.gymnasium import TTRReward

POINT = "examples/point_ttr.yaml"


def small_grid_config():
    """The point env's config with a grid that stops at y = 0.2: the env's start area lies partly beyond it."""
    config = yaml.safe_load(open(POINT))
    config["grid"] = {"lower": [-1, -1], "upper": [1, 0.2], "shape": [41, 25]}
    config["goal"] = {"type": "ball", "center": [0.6, 0.0], "radius": 0.15}
    return config


def test_the_batched_path_warns_once_naming_dimension_value_and_range():
    reward = TTRRewardFunction(small_grid_config())
    inside = np.array([[0.0, 0.0], [0.1, -0.5]])
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideGridWarning)
        reward(inside, env_reward=np.zeros(2), terminated=np.zeros(2, bool))  # no warning inside
    with pytest.warns(OutsideGridWarning, match=r"1 of 2 state\(s\) .*x1 \(dimension 1\) = 0.7, outside the grid's \[-1, 0.2\]"):
        reward(np.array([[0.0, 0.0], [0.3, 0.7]]), env_reward=np.zeros(2), terminated=np.zeros(2, bool))
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideGridWarning)
        reward(np.array([[0.0, 0.9]]), env_reward=np.zeros(1), terminated=np.zeros(1, bool))  # once only


def test_the_single_env_wrapper_warns_once_when_the_robot_leaves_the_grid():
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), small_grid_config())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env.reset(seed=0)
        for _ in range(40):  # straight up, out of the grid at y = 0.2
            _, _, terminated, truncated, _ = env.step(np.array([0.0, 1.0], dtype=np.float32))
            if terminated or truncated:
                env.reset()
    outside = [w for w in caught if issubclass(w.category, OutsideGridWarning)]
    assert len(outside) == 1 and "x1 (dimension 1)" in str(outside[0].message)
    assert "widen grid.lower / grid.upper" in str(outside[0].message)


def test_a_float32_state_at_the_bound_is_shown_with_its_rounding():
    """MountainCar's position -1.2 in float32 is -1.2000000477, beyond a grid that starts at -1.2: the message shows
    the value in full and says why, instead of "-1.2, outside the grid's [-1.2, 0.6]"."""
    from ttr_adapters.grid_watch import GridWatch
    from ttr_core.problem.grid import Grid

    watch = GridWatch(Grid((-1.2, -0.07), (0.6, 0.07), (61, 41)), ("x", "v"))
    state = np.array([-1.2, 0.0], dtype=np.float32).astype(float)
    with pytest.warns(OutsideGridWarning, match=r"x \(dimension 0\) = -1\.2000000476837158, 4\.8e-08 beyond the bound "
                                                r"\(an observation stored in float32 at the bound rounds beyond it\)"):
        watch.check_one(state, True)
    far = GridWatch(Grid((-1.2, -0.07), (0.6, 0.07), (61, 41)), ("x", "v"))
    with pytest.warns(OutsideGridWarning, match=r"x \(dimension 0\) = -1\.5, outside"):
        far.check_one(np.array([-1.5, 0.0]), True)


def test_a_state_with_no_value_is_the_nan_policys_not_beyond_the_grid():
    """The lookup flags a NaN state as outside (no bound holds it); the watch leaves it to the NaN policy, which
    names it itself, and still warns for the first state that does lie beyond, counting only those."""
    from ttr_adapters.grid_watch import GridWatch
    from ttr_core.problem.grid import Grid

    watch = GridWatch(Grid((-1.0, -1.0), (1.0, 1.0), (5, 5)), ("x", "y"))
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideGridWarning)
        watch.check_one(np.array([np.nan, 0.0]), True)
        watch.check(np.array([[0.0, np.nan], [0.0, 0.0]]), np.array([True, False]))
    assert not watch.warned
    angle = GridWatch(Grid((-1.0, 0.0), (1.0, 2 * np.pi), (5, 8), periodic=(1,)), ("x", "theta"))
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideGridWarning)
        angle.check(np.array([[0.5, np.inf]]), np.array([True]))  # an infinite angle: no cell, no value
    assert not angle.warned
    with pytest.warns(OutsideGridWarning, match=r"1 of 3 state\(s\) .*y \(dimension 1\) = 1.5"):
        watch.check(np.array([[np.nan, 0.0], [0.0, 1.5], [0.0, 0.0]]), np.array([True, True, False]))


def test_a_nan_observation_under_the_raise_policy_gives_its_error_and_no_grid_warning():
    """The single-env wrapper: a NaN state raises the NaN policy's error alone (before, an OutsideGridWarning
    said the NaN was read at the grid's edge)."""
    from ttr_adapters.nan_policy import RuntimeStateError

    class NaNAtThirdStep(gym.Wrapper):
        def reset(self, **kwargs):
            self.steps = 0
            return self.env.reset(**kwargs)

        def step(self, action):
            obs, *rest = self.env.step(action)
            self.steps += 1
            return (np.full_like(obs, np.nan) if self.steps == 3 else obs), *rest

    env = TTRReward(NaNAtThirdStep(gym.make("ttr_tasks:TTRPoint-v0")), POINT)
    env.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", OutsideGridWarning)
        with pytest.raises(RuntimeStateError, match="no value"):
            for _ in range(3):
                env.step(np.zeros(2, dtype=np.float32))
