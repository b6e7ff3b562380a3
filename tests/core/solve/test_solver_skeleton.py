"""The solver skeleton: a new solver that writes only its run gets cell labels, progress, the cap warning and final values."""

import warnings
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from ttr_core.errors import NotConvergedWarning
from ttr_core.problem.cells import BIG, FREE, initial_values
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_core.solve.solver import Solver, SolverRun
from ttr_plugins.models.simple import Isotropic


@dataclass(frozen=True)
class JacobiSettings:
    max_sweeps: int = 200
    tol: float = 1e-12


class JacobiRun(SolverRun):
    """phi_i <- min(phi_i, h / speed + min(phi_{i-1}, phi_{i+1})): 1-D Dijkstra by Jacobi sweeps."""

    stages = ("jacobi",)

    def __init__(self, phi, status, h, settings):
        self.phi, self.free, self.h = phi, status == FREE, h
        self.max_iterations, self.tol = settings.max_sweeps, settings.tol

    def iterate(self, n):
        padded = np.concatenate([[BIG], self.phi, [BIG]])
        new = np.where(self.free, np.minimum(self.phi, self.h + np.minimum(padded[:-2], padded[2:])), self.phi)
        change = float(np.max(self.phi - new))
        self.phi = new
        return change, change <= self.tol

    def values(self):
        return self.phi

    def stats(self, iterations):
        return {"sweeps": iterations["jacobi"]}


class JacobiSolver(Solver):
    name: ClassVar[str] = "jacobi"
    Settings: ClassVar[type] = JacobiSettings

    def _start(self, model, grid, goal, states, status, settings):
        return JacobiRun(initial_values(model, grid, goal, states, status, subcell=False), status, grid.spacing[0],
                         settings)


def test_skeleton_gives_the_closed_form_distance_with_goal_zero_and_obstacles_inf():
    """phi = |x| - 0.1 on grid points off the goal, 0 on it, inf on the obstacle and behind it, with stats and progress."""
    grid = Grid((-1.0,), (1.0,), (41,))
    reports = []
    phi = JacobiSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.1), Box((0.7,), (0.8,)), progress=reports.append)
    x = grid.axes[0]
    values = phi.values
    goal = Ball((0.0,), 0.1).contains(x[:, None], grid)
    nearest_goal_cell = np.abs(x[:, None] - x[goal][None, :]).min(axis=1)
    free = ~goal & (x < 0.7 - 1e-9)
    np.testing.assert_allclose(values[free], nearest_goal_cell[free], atol=1e-12)  # h / speed per grid step
    assert (values[goal] == 0).all()
    assert np.isinf(values[x >= 0.7 - 1e-9]).all()  # the obstacle, and the cells it cuts off
    assert phi.metadata["solve_stats"]["sweeps"] == reports[-1].iteration
    assert [r.stage for r in reports] == ["jacobi"] * len(reports)
    assert phi.metadata["solver"]["name"] == "jacobi"


def test_skeleton_warns_naming_the_cap_when_a_stage_does_not_converge():
    """A run that hits max_sweeps warns with NotConvergedWarning naming the solver and the cap."""
    grid = Grid((-1.0,), (1.0,), (41,))
    with pytest.warns(NotConvergedWarning, match=r"jacobi did not converge in max_sweeps=3 .*raise max_sweeps or tol"):
        JacobiSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.1), max_sweeps=3)


def test_every_builtin_solver_runs_in_the_skeleton():
    """The three built-in solvers implement only _start (and their run), not _solve."""
    from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver
    from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver
    from ttr_plugins.solvers.value_iteration import ValueIterationSolver

    for cls in (LaxFriedrichsSolver, SemiLagrangianSolver, ValueIterationSolver):
        assert "_solve" not in vars(cls) and "_start" in vars(cls)
    with warnings.catch_warnings():
        warnings.simplefilter("error", NotConvergedWarning)
        grid = Grid((-1.0,), (1.0,), (21,))
        for cls in (LaxFriedrichsSolver, SemiLagrangianSolver, ValueIterationSolver):
            phi = cls().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
            assert abs(float(phi(np.array([0.8]))) - 0.8) < 0.02, cls.name
