"""The runnable examples run and do what their docstrings say."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_own_pybullet_robot_gets_ttr_rewards(monkeypatch):
    """The own-robot example rewards every step with -phi, which rises as it heads for the goal."""
    pytest.importorskip("pybullet")
    monkeypatch.chdir(ROOT)
    rewards = load("own_pybullet_robot").main(steps=60)
    assert len(rewards) == 60 and np.all(np.isfinite(rewards))
    assert all(-30 < r < 0 for r in rewards)
    assert rewards[-1] > rewards[0] + 1.0


def test_pettingzoo_multi_car_example_drives_both_cars_home(monkeypatch):
    """The PettingZoo example's greedy TTR controller brings both cars to their own goals; the sums add up."""
    pytest.importorskip("pettingzoo")
    monkeypatch.chdir(ROOT)
    totals = load("pettingzoo_multi_car").main(seed=0)
    assert set(totals) == {"car_0", "car_1"}
    for sums in totals.values():
        assert sums["success"] == 1.0 and sums["original"] == 1000.0
        assert sums["shaped"] == pytest.approx(sums["original"] + sums["progress"])
        assert 5.0 < sums["progress"] < 12.0  # the TTR from the start, in seconds
