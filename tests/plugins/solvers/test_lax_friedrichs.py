"""Accuracy, determinism and convergence of the Lax-Friedrichs sweeping solver."""

import warnings

import numpy as np
import pytest

from tests.references import (
    WALL_LOWER,
    WALL_UPPER,
    double_integrator_band_fraction,
    dubins_disk_ttr,
    isotropic_ttr,
    wall_detour_ttr,
)
from ttr_core.errors import NotConvergedWarning, SolverError
from ttr_core.grid import Grid
from ttr_core.sets import Ball, Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic
from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver

SOLVER = LaxFriedrichsSolver()


def solve_quiet(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NotConvergedWarning)
        return SOLVER.solve(*args, **kwargs)


def isotropic_error(n, order, dim=2):
    grid = Grid((-1.0,) * dim, (1.0,) * dim, (n,) * dim)
    phi = solve_quiet(Isotropic(dim=dim, max_speed=2.0), grid, Ball((0.0,) * dim, 0.3), order=order)
    exact = isotropic_ttr(grid.states(), np.zeros(dim), 0.3, speed=2.0)
    return np.abs(phi.values.ravel() - exact)


@pytest.mark.parametrize(("dim", "n", "order", "tol"), [(2, 41, 1, 0.03), (2, 41, 2, 0.003), (3, 21, 1, 0.1), (3, 21, 2, 0.02)])
def test_isotropic_matches_distance(dim, n, order, tol):
    """For ds/dt = u, |u| <= c, phi equals distance to the goal over c."""
    err = isotropic_error(n, order, dim)
    assert err.mean() < tol
    assert err.max() < 4 * tol


@pytest.mark.parametrize(("order", "min_rate"), [(1, 1.5), (2, 3.0)])
def test_error_shrinks_under_refinement(order, min_rate):
    """Halving h cuts the mean error by at least 2^(expected order - slack)."""
    coarse, fine = isotropic_error(21, order).mean(), isotropic_error(41, order).mean()
    assert coarse / fine > min_rate


@pytest.mark.parametrize(("order", "slack"), [(1, 0.12), (2, 0.08)])
def test_isotropic_with_box_obstacle_goes_around(order, slack):
    """Behind a wall, phi is (slightly above) the shortest path around its corners: no leak through it."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (81, 81))
    wall = Box(WALL_LOWER, WALL_UPPER)
    phi = solve_quiet(Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), wall, order=order)
    s = grid.states()
    behind = (s[:, 0] >= 0.8) & (np.abs(s[:, 1]) <= 0.3)
    pts = s[behind]
    exact = wall_detour_ttr(pts)
    got = phi.values.ravel()[behind]
    assert (got >= exact - 0.01).all()  # the state constraint at the faces: never below the true time
    assert (got - exact).mean() < slack
    assert np.isinf(phi.values.ravel()[wall.contains(s)]).all()
    assert phi.metadata["solve_stats"]["sweeps"]["order_1"] < 1000  # converges


def test_double_integrator_matches_bang_bang():
    """The double integrator's phi lies between T(s) - max_ball T and T(s), T the one-switch time.

    Reaching a ball B around the origin takes no longer than reaching the origin,
    and at least T(s) - max_{q in B} T(q) (go to B, then on to the origin).
    """
    radius = 0.05
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (81, 81))
    phi = solve_quiet(DoubleIntegrator(), grid, Ball((0.0, 0.0), radius), order=2)
    assert double_integrator_band_fraction(phi.values.ravel(), grid.states(), radius) > 0.95


def test_dubins_matches_cs_paths():
    """The Dubins car's phi matches the exact CS-path time far from the goal."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (41, 41, 24), periodic=(2,))
    phi = solve_quiet(DubinsCar(), grid, Ball((0.0, 0.0), 0.5, dims=(0, 1)), order=1, tol=1e-3)
    s = grid.states()
    mask = (np.abs(s[:, 0]) <= 3.5) & (np.abs(s[:, 1]) <= 3.5) & (np.hypot(s[:, 0], s[:, 1]) > 2.5)
    exact = dubins_disk_ttr(s[mask], 0.5)
    rel = np.abs(phi.values.ravel()[mask] - exact) / exact
    assert rel.mean() < 0.15


def test_solve_is_deterministic():
    """The same problem twice gives bit-identical values."""
    grid = Grid((-2.0, -2.0, 0.0), (2.0, 2.0, 2 * np.pi), (15, 15, 8), periodic=(2,))
    args = (DubinsCar(), grid, Ball((0.0, 0.0), 0.5, dims=(0, 1)))
    a, b = solve_quiet(*args, order=2, max_sweeps=50), solve_quiet(*args, order=2, max_sweeps=50)
    assert a.values.tobytes() == b.values.tobytes()


def test_cap_warns_when_not_converged():
    """Stopping at max_sweeps warns with NotConvergedWarning."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (21, 21))
    with pytest.warns(NotConvergedWarning, match="max_sweeps=2"):
        SOLVER.solve(Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), max_sweeps=2)


def test_progress_reports_every_sweep():
    """The progress callback sees increasing sweep numbers and the cap."""
    seen = []
    grid = Grid((-1.0,), (1.0,), (21,))
    SOLVER.solve(Isotropic(dim=1), grid, Ball((0.0,), 0.1), progress=seen.append)
    assert [p.iteration for p in seen] == list(range(1, len(seen) + 1))
    assert seen[0].max_iterations == 1000


@pytest.mark.parametrize(("setting", "value"), [("order", 3), ("tol", 0.0), ("dissipation", "none")])
def test_bad_settings_raise(setting, value):
    """Invalid settings raise SolverError naming the setting."""
    with pytest.raises(SolverError, match=setting):
        SOLVER.settings(**{setting: value})


def test_goal_without_grid_points_raises():
    """A goal that contains no grid point is rejected with advice."""
    grid = Grid((-1.0,), (1.0,), (5,))
    with pytest.raises(SolverError, match="contains no grid point"):
        SOLVER.solve(Isotropic(dim=1), grid, Ball((0.25,), 0.01))
