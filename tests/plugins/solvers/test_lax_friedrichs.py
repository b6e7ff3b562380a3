"""Accuracy, determinism and convergence of the Lax-Friedrichs sweeping solver."""

import functools

import numpy as np
import pytest

from tests.plugins.solvers import solve_ignoring_convergence
from tests.references import dubins_errors
from ttr_core.errors import NotConvergedWarning, SolverError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.simple import Isotropic
from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver

SOLVER = LaxFriedrichsSolver()


solve_quiet = functools.partial(solve_ignoring_convergence, SOLVER)


def test_dubins_converges_to_the_cs_paths_from_above():
    """First-order LF on the Dubins car converges to the exact CS-path time under refinement, from above.

    Closed-form checks that a wrong model fails: every state's error is an overestimate (the
    scheme's numerical viscosity), the mean error falls by at least 1.4x from 41^2 x 24 to
    61^2 x 36 (measured: 13.6 % -> 8.0 %), and on the finer grid it is well below the 13.6 %
    by which a turn-in-place model differs from the exact time.
    """
    coarse, fine = dubins_errors(lambda grid: solve_quiet(DubinsCar(), grid, Ball((0.0, 0.0), 0.5, dims=(0, 1)),
                                                          order=1, tol=1e-3), [(41, 24), (61, 36)])
    for rel, _ in (coarse, fine):
        assert (rel > -1e-3).all()  # the sign of the bias
    assert np.abs(coarse[0]).mean() > 1.4 * np.abs(fine[0]).mean()
    assert np.abs(fine[0]).mean() < 0.75 * np.abs(fine[1]).mean()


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
