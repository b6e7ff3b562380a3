"""ttr_core.fit.model_fit, model_params and transitions on synthetic transitions with known parameters (closed-form data, no env)."""

import numpy as np
import pytest

from ttr_core.errors import ConfigError
from ttr_core.fit.model_fit import fit_model, inferred_controls
from ttr_core.fit.model_params import classify
from ttr_core.fit.transitions import Transitions, robust_sigma
from ttr_core.pipeline import build_model


def car_steps(speed, turn, n=2000, seed=0, dt=0.1):
    """Exact Dubins-car steps (constant turn rate: arcs) from random poses, angle wrapped to [-pi, pi)."""
    rng = np.random.default_rng(seed)
    s = np.column_stack([rng.uniform(-4, 4, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    w = rng.choice([-turn, turn, 0.0], n)
    theta2 = s[:, 2] + w * dt
    safe = np.where(w == 0, 1.0, w)
    dx = np.where(w == 0, speed * dt * np.cos(s[:, 2]), speed / safe * (np.sin(theta2) - np.sin(s[:, 2])))
    dy = np.where(w == 0, speed * dt * np.sin(s[:, 2]), -speed / safe * (np.cos(theta2) - np.cos(s[:, 2])))
    s2 = np.column_stack([s[:, 0] + dx, s[:, 1] + dy, (theta2 + np.pi) % (2 * np.pi) - np.pi])
    return Transitions(s, s2, dt, periods={2: 2 * np.pi})


def test_the_dubins_speed_and_turn_rate_come_back_from_exact_arcs():
    """speed is a dynamics parameter (fitted at the inferred turn rates), max_turn_rate a bound; the arcs'
    chord is the midpoint heading's, so the midpoint is chosen and both are recovered to 0.1 %."""
    fit = fit_model("dubins", {"speed": 0.5, "max_turn_rate": 3.0}, car_steps(1.3, 0.8))
    kinds = {p.name: p.kind for p in fit.parameters}
    assert kinds == {"speed": "dynamics", "max_turn_rate": "bound"}
    assert fit.at == "midpoint" and fit.controls == "inferred"
    assert fit.params["speed"] == pytest.approx(1.3, rel=1e-3)
    assert fit.params["max_turn_rate"] == pytest.approx(0.8, rel=1e-3)
    assert fit.explained_share > 0.99 and fit.outside < 0.01


def test_periodic_differences_are_wrapped():
    """A step across theta = pi is a small turn, not a turn of almost 2 pi."""
    s = np.array([[0.0, 0.0, np.pi - 0.01]])
    s2 = np.array([[0.0, 0.0, -np.pi + 0.01]])
    assert Transitions(s, s2, 0.1, periods={2: 2 * np.pi}).steps()[0, 2] == pytest.approx(0.02)
    assert Transitions(s, s2, 0.1).steps()[0, 2] == pytest.approx(-2 * np.pi + 0.02)


def test_an_isotropic_ball_fits_the_speed_radius():
    """Controls in a ball: max_speed is the radius of the inferred velocities, not a per-axis bound."""
    rng = np.random.default_rng(1)
    angle = rng.uniform(0, 2 * np.pi, 3000)
    velocity = 0.7 * np.column_stack([np.cos(angle), np.sin(angle)])
    s = rng.uniform(-1, 1, (3000, 2))
    fit = fit_model("isotropic", {"dim": 2, "max_speed": 2.0}, Transitions(s, s + 0.05 * velocity, 0.05))
    assert fit.params["max_speed"] == pytest.approx(0.7, rel=1e-6)
    assert fit.params["dim"] == 2  # an integer setting is not a parameter


def test_outliers_do_not_move_the_fit():
    """10 % of the steps stopped dead (a wall): the robust fit and the bound quantiles ignore them."""
    data = car_steps(1.0, 1.0, seed=2)
    s2 = data.next_states.copy()
    s2[::10, :2] = data.states[::10, :2]
    fit = fit_model("dubins", {"speed": 0.7, "max_turn_rate": 1.0}, Transitions(data.states, s2, 0.1, periods={2: 2 * np.pi}))
    assert fit.params["speed"] == pytest.approx(1.0, rel=2e-3)
    assert 0.85 < fit.explained_share < 0.95


def test_classify_tells_bounds_from_dynamics_and_from_nothing():
    states = np.zeros((4, 3))
    assert classify("diff_drive", {"max_speed": 1.0, "min_speed": 0.0, "max_turn_rate": 1.0}, "min_speed", states) == "bound"
    assert classify("dubins", {"speed": 1.0, "max_turn_rate": 1.0}, "speed", states) == "dynamics"
    casadi = {"states": ["x", "v"], "controls": ["u"], "f": ["v", "u"], "constants": {"unused": 2.0},
              "control_lower": [-1], "control_upper": [1]}
    assert classify("casadi", casadi, "constants.unused", np.zeros((4, 2))) is None


def test_inferred_controls_are_the_least_squares_controls():
    model = build_model("diff_drive", {})
    s = np.array([[0.0, 0.0, np.pi / 2]])
    controls, rest = inferred_controls(model, s, np.array([[0.1, 0.8, -0.3]]))
    assert controls[0].tolist() == pytest.approx([0.8, -0.3])
    assert rest[0].tolist() == pytest.approx([0.1, 0.0, 0.0])  # the sideways part no control explains


def test_robust_sigma_ignores_a_few_outliers():
    values = np.r_[np.random.default_rng(0).normal(0, 2.0, 10000), np.full(500, 1e6)]
    assert robust_sigma(values) == pytest.approx(2.0, rel=0.1)  # a standard deviation would be 2e5


def test_bad_options_name_the_field():
    data = car_steps(1.0, 1.0, n=100)
    with pytest.raises(ConfigError, match="no numeric parameter 'max_sped'.*'speed'"):
        fit_model("dubins", {}, data, names=["max_sped"])
    with pytest.raises(ConfigError, match="controls=action needs the env's actions"):
        fit_model("dubins", {}, data, controls="action")
    with pytest.raises(ConfigError, match="quantile"):
        fit_model("dubins", {}, data, quantile=0.7)
    with pytest.raises(ConfigError, match="dt=0"):
        Transitions(data.states, data.next_states, 0.0)
