"""Closed-form checks every grid solver must pass: isotropic motion and refinement, obstacles,
the double integrator, determinism."""

import functools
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


@functools.cache
def wall_solve(name, n):
    """The wall test's solve on an ``n x n`` grid of [-1, 1]^2: ``(states, phi values, converged, solve_stats)``,
    once per session (the docs test reads the same solves)."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (n, n))
    phi, converged = solve(name, Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), Box(WALL_LOWER, WALL_UPPER),
                           **ball_samples(name, 2))
    return grid.states(), phi.values.ravel(), converged, phi.metadata["solve_stats"]


def wall_excess(name, n):
    """Mean excess of phi over the exact detour time behind the wall, and the mean detour time there."""
    s, values, _, _ = wall_solve(name, n)
    behind = (s[:, 0] >= 0.8) & (np.abs(s[:, 1]) <= 0.3)
    exact = wall_detour_ttr(s[behind])
    return (values[behind] - exact).mean(), exact.mean()


@pytest.mark.parametrize("name", SOLVERS)
def test_box_obstacle_goes_around(name):
    """Behind a wall, phi is the shortest path around its corners: never below it, above it by an excess that
    halves with the grid spacing (first order; measured 41^2 -> 81^2: 1.9x to 2.1x) and that is a small part of
    the detour itself; inf inside the wall; and the solve converges."""
    wall = Box(WALL_LOWER, WALL_UPPER)
    excess = []
    for n in (41, 81):
        s, values, converged, _ = wall_solve(name, n)
        assert converged
        behind = (s[:, 0] >= 0.8) & (np.abs(s[:, 1]) <= 0.3)
        got, exact = values[behind], wall_detour_ttr(s[behind])
        assert (got >= exact - 0.01).all()  # no leak through the wall
        assert np.isinf(values[wall.contains(s)]).all()
        excess.append(wall_excess(name, n)[0])
    detour = (exact - (np.hypot(s[behind, 0], s[behind, 1]) - 0.2)).mean()  # the wall's cost: 0.39 s
    assert excess[0] > 1.6 * excess[1]
    assert excess[1] < 0.35 * detour


def test_the_solvers_page_quotes_the_wall_test():
    """docs/solvers.md's figures of the wall test are its solves at 81^2 (h = 0.025): the semi-Lagrangian and
    Lax-Friedrichs excesses behind the wall, the mean path time there, and Lax-Friedrichs' sweeps per stage."""
    from pathlib import Path

    page = " ".join((Path(__file__).resolve().parents[3] / "docs" / "solvers.md").read_text().split())
    semi, path = wall_excess("semi_lagrangian", 81)
    first, second = wall_excess("lax_friedrichs-1", 81)[0], wall_excess("lax_friedrichs-2", 81)[0]
    assert f"(isotropic test: +{semi:.3f} on paths of length ~{path:.1f} at h = 0.025)" in page
    assert f"(isotropic test, 81^2: +{second:.3f} with order 2, +{first:.3f} with order 1, on paths of length " \
           f"~{path:.1f})" in page
    sweeps = wall_solve("lax_friedrichs-2", 81)[3]["sweeps"]
    assert f"the solve converges in {sweeps['order_1']} + {sweeps['order_2']} sweeps" in page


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
