"""One control-sampling knob: a sampled-control model's control_points_per_dim is what every solver uses."""

import pytest

from ttr_core.pipeline import TTRProblem
from ttr_plugins.solvers.sampled_dynamics import control_points, control_set_samples

pytest.importorskip("casadi")


def _config(points, solver, settings=None):
    """A non-affine 1-D CasADi model (speed u*|u|): sampled controls."""
    return {
        "model": {"name": "casadi", "params": {"states": ["x"], "controls": ["u"], "f": ["u*fabs(u)"],
                                               "control_lower": [-1], "control_upper": [1],
                                               "control_points_per_dim": points}},
        "grid": {"lower": [-1], "upper": [1], "shape": [41]},
        "goal": {"type": "ball", "center": [0.0], "radius": 0.1},
        "solver": {"name": solver, "settings": settings or {}},
    }


@pytest.mark.parametrize("points", [2, 5, 11])
def test_the_models_setting_is_the_default_sample(points):
    """control_set_samples follows the model's control_points_per_dim when the solver sets nothing, else the setting."""
    model = TTRProblem.from_config(_config(points, "semi_lagrangian")).model
    assert control_points(model, None) == points and len(control_set_samples(model, None)) == points
    assert len(control_set_samples(model, 7)) == 7


def test_semi_lagrangian_uses_the_models_sample():
    """semi_lagrangian's solve_stats report the model's number of controls."""
    for points in (3, 9):
        stats = TTRProblem.from_config(_config(points, "semi_lagrangian")).solve().metadata["solve_stats"]
        assert stats["controls"] == points


@pytest.mark.parametrize("solver", ["semi_lagrangian", "lax_friedrichs", "value_iteration"])
def test_every_solver_follows_the_models_sample(solver):
    """For dx/dt = 1 - u^2 only u = 0 moves: 3 points per control contain it (TTR from -0.6 is 0.5 s), the
    2 corners do not (nothing can reach the goal: an error). Each solver follows the model's sample."""
    if solver == "value_iteration":
        pytest.importorskip("torch")
    from ttr_core.errors import TTRError

    config = _config(3, solver)
    config["model"]["params"]["f"] = ["1 - u*u"]
    with_zero = TTRProblem.from_config(config).solve()
    assert float(with_zero([[-0.6]])[0]) == pytest.approx(0.5, abs=0.06)
    config["model"]["params"]["control_points_per_dim"] = 2
    with pytest.raises(TTRError, match="can reach it|does not move"):  # no sampled control moves the state
        TTRProblem.from_config(config).solve()


def test_lax_friedrichs_checks_its_setting():
    """lax_friedrichs refuses control_samples below 2 like the other solvers."""
    from ttr_core.errors import SolverError

    with pytest.raises(SolverError, match="control_samples"):
        TTRProblem.from_config(_config(5, "lax_friedrichs", {"control_samples": 1})).solve()
