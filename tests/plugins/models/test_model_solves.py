"""Models solved end to end: CasADi against built-ins and closed forms, the quadrotor split against 6-D."""


import numpy as np
import pytest

from tests.plugins.solvers import solve_ignoring_convergence
from tests.references import double_integrator_band_fraction
from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_plugins.models.car5d import Car5D
from ttr_plugins.models.casadi_model import CasadiDynamics
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.quadrotor import PlanarQuadrotor
from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver
from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver


def test_casadi_dubins_equals_builtin_ttr():
    """A CasADi-declared Dubins car gives the built-in Dubins car's TTR on the same grid to 1e-9."""
    model = CasadiDynamics.from_expressions(
        states=["x", "y", "theta"], controls=["omega"], f=["v*cos(theta)", "v*sin(theta)", "omega"],
        constants={"v": 1.0}, control_lower=[-1], control_upper=[1],
    )
    grid = Grid((-3.0, -3.0, 0.0), (3.0, 3.0, 2 * np.pi), (25, 25, 16), periodic=(2,))
    goal = Ball((0.0, 0.0), 0.5, dims=(0, 1))
    ours = solve_ignoring_convergence(LaxFriedrichsSolver(), model, grid, goal, tol=1e-4)
    builtin = solve_ignoring_convergence(LaxFriedrichsSolver(), DubinsCar(), grid, goal, tol=1e-4)
    finite = np.isfinite(builtin.values)
    assert finite.mean() > 0.99
    np.testing.assert_allclose(ours.values[finite], builtin.values[finite], atol=1e-9, rtol=0)


def test_casadi_double_integrator_matches_closed_form():
    """A CasADi double integrator's TTR lies within a first-order band of the bang-bang time."""
    model = CasadiDynamics.from_expressions(
        states=["x", "v"], controls=["u"], f=["v", "u"], control_lower=[-1], control_upper=[1]
    )
    radius = 0.05
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (61, 61))
    phi = solve_ignoring_convergence(LaxFriedrichsSolver(), model, grid, Ball((0.0, 0.0), radius), order=2)
    assert double_integrator_band_fraction(phi.values.ravel(), grid.states(), radius) > 0.95


def test_car5d_solves_and_slows_with_weaker_acceleration():
    """Car5D's TTR is finite off the goal, 0 on it, and grows when the acceleration bounds shrink."""
    grid = Grid((-2.0, -2.0, 0.0, 0.0, -1.0), (2.0, 2.0, 2 * np.pi, 1.0, 1.0), (11, 11, 8, 5, 5), periodic=(2,))
    goal = Ball((0.0, 0.0), 0.6, dims=(0, 1))
    fast = solve_ignoring_convergence(SemiLagrangianSolver(), Car5D(2.0, 2.0), grid, goal, tol=1e-3)
    slow = solve_ignoring_convergence(SemiLagrangianSolver(), Car5D(0.5, 0.5), grid, goal, tol=1e-3)
    s = grid.states()
    on_goal = goal.contains(s, grid)
    assert (fast.values.ravel()[on_goal] == 0).all()
    far = np.hypot(s[:, 0], s[:, 1]) > 1.5
    assert np.isfinite(fast.values.ravel()[far]).all()
    assert np.median(slow.values.ravel()[far]) > np.median(fast.values.ravel()[far])
    # a 3-D Dubins car with the top speed and turn rate can only be faster
    dubins = solve_ignoring_convergence(SemiLagrangianSolver(), DubinsCar(speed=1.0, max_turn_rate=1.0),
                   Grid((-2.0, -2.0, 0.0), (2.0, 2.0, 2 * np.pi), (11, 11, 8), periodic=(2,)), goal, tol=1e-3)
    assert np.median(fast.values.ravel()[far]) > np.median(dubins(s[far][:, :3]))


@pytest.mark.slow  # the default suite's smoke of the bound: tests/test_examples.py (2-D, closed forms)
def test_quadrotor_split_is_a_lower_bound_of_the_full_6d_ttr():
    """The default (x, v_x, psi, omega) + (z, v_z, psi, omega) split, combined by max, is a lower bound
    of the full 6-D TTR on a coarse grid, 0 on the goal and within a factor ~2 near it."""
    pytest.importorskip("torch")
    from ttr_plugins.solvers.value_iteration import ValueIterationSolver

    quad = PlanarQuadrotor()
    grid = Grid((-2.0, -2.0, -2.0, -2.0, -1.0, -2.0), (2.0, 2.0, 2.0, 2.0, 1.0, 2.0), (5,) * 6)
    goal = Box((-0.6, -0.6, -0.35), (0.6, 0.6, 0.35), dims=(0, 2, 4))
    solver = ValueIterationSolver()  # the vectorized solver is the quicker one on a full 6-D grid
    full = solve_ignoring_convergence(solver, quad, grid, goal, tol=1e-3, evaluation_steps=16)
    split = solve_ignoring_convergence(solver, Decomposed(quad, quad.default_subsystems), grid, goal, tol=1e-3, evaluation_steps=16)
    s = grid.states()
    exact, lower = full.values.ravel(), split(s)
    assert np.isfinite(exact).all()
    assert (lower <= exact + 1e-6).all()
    on_goal = goal.contains(s, grid)
    assert (lower[on_goal] == 0).all() and (exact[on_goal] == 0).all()
    near = (exact > 0) & (exact < 1.0)
    assert near.sum() > 100
    assert (lower[near] / exact[near]).mean() > 0.5
    # the subsystems really are 4-D grids over their own dimensions
    assert [c[1].grid.shape for c in split.components] == [(5,) * 4, (5,) * 4]
