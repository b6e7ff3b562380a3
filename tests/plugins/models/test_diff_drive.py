"""The differential-drive model: the Dubins car with the speed as a control."""

import numpy as np
import pytest

from ttr_core.errors import ConfigError
from ttr_core.pipeline import TTRProblem
from ttr_plugins.models.diff_drive import DifferentialDrive


def _problem(model, obstacles=None, shape=(41, 41, 36)):
    config = {
        "model": model,
        "grid": {"lower": [-3, -3, "-pi"], "upper": [3, 3, "pi"], "shape": list(shape), "periodic": [2]},
        "goal": {"type": "ball", "center": [0.0, 0.0], "radius": 0.4, "dims": [0, 1]},
        "solver": {"name": "semi_lagrangian", "settings": {"tol": 1e-4}},
    }
    if obstacles:
        config["obstacles"] = obstacles
    return TTRProblem.from_config(config)


@pytest.fixture(scope="module")
def states():
    return np.random.default_rng(0).uniform([-2.5, -2.5, -3.1], [2.5, 2.5, 3.1], (2000, 3))


def test_speed_range_is_checked():
    """min_speed above max_speed is refused, naming the field."""
    with pytest.raises(ConfigError, match="min_speed"):
        DifferentialDrive(max_speed=1.0, min_speed=2.0)


def test_turning_in_place_never_takes_longer_than_the_dubins_car(states):
    """Speed in [0, 1] reaches the goal no later than the constant-speed car, and beats it somewhere."""
    free = _problem({"name": "diff_drive", "params": {"max_speed": 1.0}}).solve()
    dubins = _problem({"name": "dubins", "params": {"speed": 1.0}}).solve()
    a, b = free(states), dubins(states)
    assert np.all(a <= b + 0.05)
    assert np.mean(b - a) > 0.2


def test_bounds_from_straight_lines_and_turning_in_place(states):
    """(distance - r) / v <= phi <= |heading error| / omega + (distance - r) / v, up to grid error."""
    phi = _problem({"name": "diff_drive", "params": {"max_speed": 1.0, "max_turn_rate": 1.0}}).solve()(states)
    distance = np.hypot(states[:, 0], states[:, 1]) - 0.4
    heading_error = np.abs(np.angle(np.exp(1j * (np.arctan2(-states[:, 1], -states[:, 0]) - states[:, 2]))))
    outside = distance > 0.1
    assert np.all(phi[outside] >= distance[outside] - 0.08)
    assert np.all(phi[outside] <= heading_error[outside] + distance[outside] + 0.15)


def test_constant_speed_is_the_dubins_car(states):
    """With min_speed = max_speed the model's TTR is the Dubins car's."""
    same = _problem({"name": "diff_drive", "params": {"max_speed": 1.0, "min_speed": 1.0}}).solve()(states)
    dubins = _problem({"name": "dubins", "params": {"speed": 1.0}}).solve()(states)
    finite = np.isfinite(same) & np.isfinite(dubins) & (dubins < 12)
    np.testing.assert_allclose(same[finite], dubins[finite], atol=0.05)


def test_diff_drive_page_figures_are_the_blocked_layout_solves():
    """docs/models/diff-drive.md's three figures are what the two blocked-layout configs solve to."""
    import re
    from pathlib import Path

    import yaml

    from ttr_core.pipeline import TTRProblem

    root = Path(__file__).resolve().parents[3]
    values = []
    for name in ("car_blocked_ttr.yaml", "car_blocked_diffdrive_ttr.yaml"):
        config = yaml.safe_load(open(root / "examples" / name))
        problem = TTRProblem.from_config({k: config[k] for k in ("model", "grid", "goal", "obstacles", "solver")})
        values.append(problem.solve().values)
    dubins, diff = values
    both = np.isfinite(dubins) & np.isfinite(diff)
    page = (root / "docs" / "models" / "diff-drive.md").read_text()
    claims = dict(re.findall(r"<!-- claim:(\S+) -->(.*?) s<!-- /claim -->", page))
    assert claims == {"dubins-max": f"{dubins[np.isfinite(dubins)].max():.1f}",
                      "diff-max": f"{diff[np.isfinite(diff)].max():.1f}",
                      "mean-gap": f"{(dubins[both] - diff[both]).mean():.1f}"}
