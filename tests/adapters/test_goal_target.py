"""``target: goal``: a distance transform measures the distance to the centre of the config's own goal."""

import numpy as np
import pytest
import yaml

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.goal_target import resolve_goal_target
from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box, Union

CONFIG = "examples/point_ttr.yaml"


def _config(goal, **params):
    config = yaml.safe_load(open(CONFIG))
    config["goal"] = goal
    config["transform"] = {"name": "distance_progress", "params": {"target": "goal", **params}}
    return config


def test_the_target_is_the_centre_of_a_box_goal_on_its_dims():
    fn = TTRRewardFunction(_config({"type": "box", "lower": [0.5, -1.0], "upper": [1.5, -0.5]}, scale=2.0))
    assert fn.transform.target == (1.0, -0.75) and tuple(fn.transform.dims) == (0, 1)
    states, prev = np.array([[1.0, 0.25]]), np.array([[1.0, 1.25]])
    out = fn(states, env_reward=np.zeros(1), terminated=np.zeros(1, bool), prev_states=prev,
             prev_ttr=fn.ttr(prev), valid_prev=np.ones(1, bool))
    np.testing.assert_allclose(out.reward, 2.0 * (2.0 - 1.0))  # the distance to (1, -0.75) fell from 2 to 1


def test_the_target_of_a_ball_goal_is_its_centre_and_given_dims_are_kept():
    fn = TTRRewardFunction(_config({"type": "ball", "center": [0.2, 0.3], "radius": 0.3}))
    assert fn.transform.target == (0.2, 0.3)
    goal = Ball((0.2, 0.3), 0.3, dims=(0, 1))
    assert resolve_goal_target({"target": "goal", "dims": [1, 0]}, goal, None)["dims"] == [1, 0]


def test_a_box_across_the_seam_of_a_periodic_angle_has_its_centre_on_the_seam():
    grid = Grid((-1.0, -np.pi), (1.0, np.pi), (11, 16), periodic=(1,))
    box = Box((-0.5, 3.0), (0.5, -3.0), dims=(0, 1))  # theta from 3 round through pi to -3
    target = resolve_goal_target({"target": "goal"}, box, grid)["target"]
    assert target[0] == 0.0 and abs(abs(target[1]) - np.pi) < 1e-9


def test_a_goal_without_a_centre_or_a_moving_goal_is_refused_naming_the_field():
    union = Union((Box((0.0,), (1.0,)), Box((2.0,), (3.0,))))
    with pytest.raises(ConfigError, match="transform.params.target: 'goal' takes the centre of a box or ball") as err:
        resolve_goal_target({"target": "goal"}, union, None)
    assert err.value.field == "transform.params.target"
    with pytest.raises(ConfigError, match="the goal moves every episode"):
        resolve_goal_target({"target": "goal"}, Box((0.0,), (1.0,)), None, goal_conditioned=True)
    assert resolve_goal_target({"target": [1.0]}, union, None) == {"target": [1.0]}  # a list passes as given
