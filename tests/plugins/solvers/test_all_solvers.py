"""Closed-form checks every grid solver must pass: obstacles, the double integrator, determinism."""

import warnings

import numpy as np
import pytest

from tests.references import (
    WALL_LOWER,
    WALL_UPPER,
    double_integrator_band_fraction,
    wall_detour_ttr,
)
from ttr_core.errors import NotConvergedWarning
from ttr_core.grid import Grid
from ttr_core.registry import get_registry
from ttr_core.sets import Ball, Box
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

# name -> (registered solver, settings, mean excess allowed behind the wall)
SOLVERS = {
    "lax_friedrichs-1": ("lax_friedrichs", {"order": 1}, 0.12),
    "lax_friedrichs-2": ("lax_friedrichs", {"order": 2}, 0.08),
    "semi_lagrangian": ("semi_lagrangian", {}, 0.05),
    "value_iteration": ("value_iteration", {}, 0.08),
}
BALL_SAMPLES = {"semi_lagrangian": 9, "value_iteration": 9}  # isotropic motion's ball of controls


def solve(name, *args, **extra):
    """Solve with the named configuration; returns ``(phi, converged)``."""
    solver, settings, _ = SOLVERS[name]
    if solver not in get_registry().entries["solver"]:
        pytest.skip(f"{solver} is not installed (its extra is missing)")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", NotConvergedWarning)
        phi = get_registry().solver(solver)().solve(*args, **settings, **extra)
    return phi, not any(issubclass(w.category, NotConvergedWarning) for w in caught)


@pytest.mark.parametrize("name", SOLVERS)
def test_box_obstacle_goes_around(name):
    """Behind a wall, phi is the shortest path around its corners (never below it, a little above),
    inf inside it, and the solve converges."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (81, 81))
    wall = Box(WALL_LOWER, WALL_UPPER)
    extra = {"control_samples": BALL_SAMPLES[name]} if name in BALL_SAMPLES else {}
    phi, converged = solve(name, Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), wall, **extra)
    assert converged
    s = grid.states()
    behind = (s[:, 0] >= 0.8) & (np.abs(s[:, 1]) <= 0.3)
    got, exact = phi.values.ravel()[behind], wall_detour_ttr(s[behind])
    assert (got >= exact - 0.01).all()  # no leak through the wall
    assert (got - exact).mean() < SOLVERS[name][2]
    assert np.isinf(phi.values.ravel()[wall.contains(s)]).all()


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
