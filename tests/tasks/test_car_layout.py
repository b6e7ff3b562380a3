"""The car layouts: the blocked and trap ones close the straight path, and the shipped configs match the envs."""

import gymnasium as gym
import numpy as np
import pytest

import ttr_tasks  # noqa: F401
from ttr_core.pipeline import TTRProblem
from ttr_tasks.car_layout import (
    BLOCKING_WALL,
    GOAL_LOWER,
    GOAL_UPPER,
    START_LOWER,
    START_UPPER,
    TRAP_OBSTACLES,
    layout_obstacles,
)


def test_unknown_layout_names_the_valid_ones():
    """A misspelt layout raises naming the valid layouts."""
    with pytest.raises(ValueError, match="blocked"):
        layout_obstacles("blokced")


@pytest.mark.parametrize("wall", [BLOCKING_WALL, TRAP_OBSTACLES[0]], ids=["blocked", "trap"])
def test_blocking_wall_crosses_every_straight_line_from_start_to_goal(wall):
    """Segments from the start area's corners to the goal's corners all cross the blocking wall's band."""
    (lo_x, lo_y), (hi_x, hi_y) = wall.bounds((0, 1))
    for sx in (START_LOWER[0], START_UPPER[0]):
        for gx in (GOAL_LOWER[0], GOAL_UPPER[0]):
            for sy, gy in ((START_UPPER[1], GOAL_LOWER[1]), (START_LOWER[1], GOAL_UPPER[1])):
                t = (0.5 * (lo_y + hi_y) - sy) / (gy - sy)
                x = sx + t * (gx - sx)
                assert lo_x <= x <= hi_x


def test_blocked_config_file_matches_the_env_geometry():
    """examples/car_blocked_ttr.yaml solves the problem TTRCar-v0(layout='blocked') derives."""
    env = gym.make("ttr_tasks:TTRCar-v0", layout="blocked")
    derived = TTRProblem.from_config(env.unwrapped.ttr_config())
    shipped = TTRProblem.from_config("examples/car_blocked_ttr.yaml")
    env.close()
    d, s = derived.obstacles.to_dict()["sets"], shipped.obstacles.to_dict()["sets"]
    assert len(d) == len(s) == 8
    for a, b in zip(d, s, strict=True):
        np.testing.assert_allclose(a["lower"], b["lower"], atol=1e-5)
        np.testing.assert_allclose(a["upper"], b["upper"], atol=1e-5)
    assert derived.goal.to_dict() == shipped.goal.to_dict()


@pytest.mark.parametrize(("path", "layout", "shape", "inflate"), [
    ("examples/car_diffdrive_ttr.yaml", "paper", (81, 81, 48), None),
    ("examples/car_blocked_diffdrive_ttr.yaml", "blocked", (81, 81, 48), None),
    ("examples/car_cspace_ttr.yaml", "paper", (161, 161, 48), 0.17),
    ("examples/car_blocked_cspace_ttr.yaml", "blocked", (161, 161, 48), 0.17),
    ("examples/car_trap_ttr.yaml", "trap", (161, 161, 48), 0.17),
])
def test_differential_drive_configs_match_the_layout(path, layout, shape, inflate):
    """Each shipped diff-drive config is car_ttr_config of its layout, grid and inflation with the diff_drive model."""
    from ttr_tasks.car_layout import car_ttr_config

    derived = TTRProblem.from_config(car_ttr_config(layout, shape, inflate=inflate, model="diff_drive"))
    shipped = TTRProblem.from_config(path)
    assert type(shipped.model).__name__ == "DifferentialDrive" and shipped.model.min_speed == 0.0
    assert derived.grid.shape == shipped.grid.shape
    for a, b in zip(derived.obstacles.to_dict()["sets"], shipped.obstacles.to_dict()["sets"], strict=True):
        np.testing.assert_allclose(a["lower"], b["lower"], atol=1e-4)
        np.testing.assert_allclose(a["upper"], b["upper"], atol=1e-4)


def test_trap_is_a_local_optimum_of_the_distance_but_not_of_the_ttr():
    """In the trap layout the cup's bottom is nearer S_g than the way out, yet its TTR is higher."""
    from ttr_tasks.car_layout import car_ttr_config

    phi = TTRProblem.from_config(car_ttr_config("trap", (81, 81, 24), inflate=0.17, model="diff_drive")).solve()
    goal = np.array([4.0, 4.0])
    in_cup, way_out = np.array([3.5, 1.4, 1.57]), np.array([-3.0, -1.5, 1.57])
    assert np.linalg.norm(in_cup[:2] - goal) < np.linalg.norm(way_out[:2] - goal) - 5.0
    assert phi(in_cup[None])[0] > phi(way_out[None])[0] + 3.0
