"""Closed-form checks every grid solver must pass: isotropic motion and refinement, obstacles,
the double integrator, determinism."""

import warnings

import numpy as np
import pytest

from tests.references import (
    WALL_LOWER,
    WALL_UPPER,
    double_integrator_band_fraction,
    isotropic_ttr,
    wall_detour_ttr,
)
from ttr_core.errors import NotConvergedWarning
from ttr_core.plugins.registry import get_registry
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

# name -> (registered solver, settings)
SOLVERS = {
    "lax_friedrichs-1": ("lax_friedrichs", {"order": 1}),
    "lax_friedrichs-2": ("lax_friedrichs", {"order": 2}),
    "semi_lagrangian": ("semi_lagrangian", {}),
    "value_iteration": ("value_iteration", {}),
}
# name -> mean-error bound of isotropic motion at (2-D, 41^2) and (3-D, 21^3); max error < 4x it
ISOTROPIC_TOL = {
    "lax_friedrichs-1": {2: 0.03, 3: 0.1},
    "lax_friedrichs-2": {2: 0.003, 3: 0.02},
    "semi_lagrangian": {2: 0.004, 3: 0.02},
    "value_iteration": {2: 0.005, 3: 0.03},
}
# name -> least ratio of mean errors at h and h/2 (isotropic 2-D, 21^2 vs 41^2)
REFINEMENT_RATE = {"lax_friedrichs-1": 1.5, "lax_friedrichs-2": 3.0, "semi_lagrangian": 1.6, "value_iteration": 1.6}


def ball_samples(name, dim):
    """Control samples of isotropic motion's ball for the sampling solvers (LF uses the exact ball)."""
    return {"control_samples": 9 if dim == 2 else 5} if not name.startswith("lax_friedrichs") else {}


def solve(name, *args, **extra):
    """Solve with the named configuration; returns ``(phi, converged)``."""
    solver, settings = SOLVERS[name]
    if solver not in get_registry().entries["solver"]:
        pytest.skip(f"{solver} is not installed (its extra is missing)")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NotConvergedWarning)
        phi = get_registry().solver(solver)().solve(*args, **settings, **extra)
    return phi, not any(issubclass(w.category, NotConvergedWarning) for w in caught)


def isotropic_error(name, n, dim=2):
    grid = Grid((-1.0,) * dim, (1.0,) * dim, (n,) * dim)
    phi, _ = solve(name, Isotropic(dim=dim, max_speed=2.0), grid, Ball((0.0,) * dim, 0.3), **ball_samples(name, dim))
    return np.abs(phi.values.ravel() - isotropic_ttr(grid.states(), np.zeros(dim), 0.3, speed=2.0))


@pytest.mark.parametrize(("dim", "n"), [(2, 41), (3, 21)])
@pytest.mark.parametrize("name", SOLVERS)
def test_isotropic_matches_distance(name, dim, n):
    """For ds/dt = u, |u| <= c, phi equals distance to the goal over c."""
    err = isotropic_error(name, n, dim)
    tol = ISOTROPIC_TOL[name][dim]
    assert err.mean() < tol
    assert err.max() < 4 * tol


@pytest.mark.parametrize("name", SOLVERS)
def test_error_shrinks_under_refinement(name):
    """Halving h cuts the mean error by at least the solver's expected rate."""
    assert isotropic_error(name, 21).mean() / isotropic_error(name, 41).mean() > REFINEMENT_RATE[name]


@pytest.mark.parametrize("name", SOLVERS)
def test_box_obstacle_goes_around(name):
    """Behind a wall, phi is the shortest path around its corners: never below it, above it by an excess that
    halves with the grid spacing (first order; measured 41^2 -> 81^2: 1.9x to 2.1x) and that is a small part of
    the detour itself; inf inside the wall; and the solve converges."""
    wall = Box(WALL_LOWER, WALL_UPPER)
    excess = []
    for n in (41, 81):
        grid = Grid((-1.0, -1.0), (1.0, 1.0), (n, n))
        phi, converged = solve(name, Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), wall, **ball_samples(name, 2))
        assert converged
        s = grid.states()
        behind = (s[:, 0] >= 0.8) & (np.abs(s[:, 1]) <= 0.3)
        got, exact = phi.values.ravel()[behind], wall_detour_ttr(s[behind])
        assert (got >= exact - 0.01).all()  # no leak through the wall
        assert np.isinf(phi.values.ravel()[wall.contains(s)]).all()
        excess.append((got - exact).mean())
    detour = (exact - (np.hypot(s[behind, 0], s[behind, 1]) - 0.2)).mean()  # the wall's cost: 0.39 s
    assert excess[0] > 1.6 * excess[1]
    assert excess[1] < 0.35 * detour


@pytest.mark.parametrize("name", ["lax_friedrichs-2", "semi_lagrangian", "value_iteration"])
def test_double_integrator_matches_bang_bang(name):
    """The double integrator's phi lies in a first-order band around the one-switch bang-bang time."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (81, 81))
    phi, _ = solve(name, DoubleIntegrator(), grid, Ball((0.0, 0.0), 0.05))
    assert double_integrator_band_fraction(phi.values.ravel(), grid.states(), 0.05) > 0.95


@pytest.mark.parametrize("name", SOLVERS)
def test_solve_is_deterministic(name):
    """The same input gives bit-identical output."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (25, 25))
    (a, _), (b, _) = (solve(name, Isotropic(dim=2), grid, Ball((0.2, 0.0), 0.2)) for _ in range(2))
    assert a.content_hash == b.content_hash


def test_no_cap_spike_at_an_obstacle_face():
    """Free states between the last free node and the wall read the distance, not a blend with the cap:
    on the goal side of the test wall phi stays within two cells of the straight-line time, and behind it
    within two cells of the detour (before the boundary fill, the front's largest error was 0.92 s,
    18 cells' worth)."""
    wall = Box(WALL_LOWER, WALL_UPPER)
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (41, 41))
    h = grid.spacing[0]
    phi, _ = solve("semi_lagrangian", Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), wall, **ball_samples("semi_lagrangian", 2))
    y = np.linspace(-0.3, 0.3, 13)
    front = np.stack([np.full_like(y, WALL_LOWER[0] - 0.2 * h), y], axis=1)  # 1 cm off the face, outside it
    back = np.stack([np.full_like(y, WALL_UPPER[0] + 0.2 * h), y], axis=1)
    assert not wall.contains(front).any() and not wall.contains(back).any()
    front_error = phi(front) - isotropic_ttr(front, np.zeros(2), 0.2)
    back_error = phi(back) - wall_detour_ttr(back)
    assert np.abs(front_error).max() < 2 * h, front_error
    assert np.abs(back_error).max() < 2 * h, back_error
    assert phi(front).max() < 0.5 * phi.cap
