"""The car layouts: the blocked one closes the straight path, and the shipped configs match the envs."""

import gymnasium as gym
import numpy as np
import pytest

import ttr_plugins.envs  # noqa: F401
from ttr_core.problem import TTRProblem
from ttr_plugins.envs.car_layout import BLOCKING_WALL, GOAL_LOWER, GOAL_UPPER, START_LOWER, START_UPPER, layout_obstacles


def test_unknown_layout_names_the_valid_ones():
    """A misspelt layout raises naming the valid layouts."""
    with pytest.raises(ValueError, match="blocked"):
        layout_obstacles("blokced")


def test_blocking_wall_crosses_every_straight_line_from_start_to_goal():
    """Segments from the start area's corners to the goal's corners all cross the blocking wall's band."""
    (lo_x, lo_y), (hi_x, hi_y) = BLOCKING_WALL.bounds((0, 1))
    for sx in (START_LOWER[0], START_UPPER[0]):
        for gx in (GOAL_LOWER[0], GOAL_UPPER[0]):
            for sy, gy in ((START_UPPER[1], GOAL_LOWER[1]), (START_LOWER[1], GOAL_UPPER[1])):
                t = (0.5 * (lo_y + hi_y) - sy) / (gy - sy)
                x = sx + t * (gx - sx)
                assert lo_x <= x <= hi_x


def test_blocked_config_file_matches_the_env_geometry():
    """examples/car_blocked_ttr.yaml solves the problem TTRCar-v0(layout='blocked') derives."""
    env = gym.make("ttr_plugins.envs:TTRCar-v0", layout="blocked")
    derived = TTRProblem.from_config(env.unwrapped.ttr_config())
    shipped = TTRProblem.from_config("examples/car_blocked_ttr.yaml")
    env.close()
    d, s = derived.obstacles.to_dict()["sets"], shipped.obstacles.to_dict()["sets"]
    assert len(d) == len(s) == 8
    for a, b in zip(d, s, strict=True):
        np.testing.assert_allclose(a["lower"], b["lower"], atol=1e-5)
        np.testing.assert_allclose(a["upper"], b["upper"], atol=1e-5)
    assert derived.goal.to_dict() == shipped.goal.to_dict()
