"""Tests of decomposition: closedness check, max combination as a lower bound, persistence."""

import numpy as np
import pytest

from ttr_core.artifact.decomposed_ttr import DecomposedTTRFunction
from ttr_core.artifact.load import load_ttr
from ttr_core.errors import SolverError
from ttr_core.problem.decomposed_model import Decomposed
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.simple import Isotropic
from ttr_plugins.solvers.lax_friedrichs import LaxFriedrichsSolver


def test_open_subsystem_is_rejected():
    """A Dubins (x, y) subsystem depends on theta, so it is not closed."""
    with pytest.raises(SolverError, match="not closed"):
        Decomposed(DubinsCar(), ((0, 1),)).subsystem_model(0)


def test_decomposed_ttr_is_lower_bound_and_exact_on_axes(tmp_path):
    """max of per-axis TTRs lower-bounds the full TTR, matches it on the axes, and round-trips."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (41, 41))
    goal = Box((-0.2, -0.2), (0.2, 0.2))
    solver = LaxFriedrichsSolver()
    model = Isotropic(dim=2)
    full = solver.solve(model, grid, goal, order=2)
    split = solver.solve(Decomposed(model, ((0,), (1,))), grid, goal, order=2)
    assert isinstance(split, DecomposedTTRFunction)
    s = grid.states()
    assert (split(s) <= full(s) + 0.01).all()
    on_axis = np.abs(s[:, 1]) < 1e-12
    np.testing.assert_allclose(split(s[on_axis]), np.maximum(np.abs(s[on_axis, 0]) - 0.2, 0), atol=0.01)
    loaded = load_ttr(split.save(tmp_path / "split.npz"))
    np.testing.assert_array_equal(loaded(s), split(s))


def test_subsystem_dependence_is_the_full_models_restricted_to_its_dims():
    """A subsystem depends on those of its dimensions that the full model depends on (indices renumbered)."""
    from ttr_plugins.models.quadrotor import PlanarQuadrotor

    quad = Decomposed(PlanarQuadrotor(), PlanarQuadrotor.default_subsystems)
    assert quad.subsystem_model(0).state_dependence() == (1, 2, 3)  # (x, v_x, psi, omega): all but x
    assert quad.subsystem_model(1).state_dependence() == (1, 2, 3)
