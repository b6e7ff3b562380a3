"""Accuracy and behaviour of the torch semi-Lagrangian value-iteration solver."""

import functools

import numpy as np
import pytest

from tests.plugins.solvers import solve_ignoring_convergence
from tests.references import (
    dubins_errors,
    isotropic_ttr,
)
from ttr_core.errors import NotConvergedWarning, SolverError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic
from ttr_plugins.solvers.sampled_dynamics import control_set_samples
from ttr_plugins.solvers.value_iteration import ValueIterationSolver

torch = pytest.importorskip("torch")
SOLVER = ValueIterationSolver()


solve_quiet = functools.partial(solve_ignoring_convergence, SOLVER)


def test_precomputed_and_streamed_stencils_agree():
    """The precomputed-stencil path and the low-memory path reach the same fixed point."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (31, 31))
    args = (Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2))
    fast = solve_quiet(*args, control_samples=5, tol=1e-10)
    slow = solve_quiet(*args, control_samples=5, tol=1e-10, stencil_memory_mb=0, max_iterations=20000)
    np.testing.assert_allclose(fast.values, slow.values, atol=1e-6)


def test_dubins_converges_to_the_cs_paths_from_above():
    """Value iteration on the Dubins car converges to the exact CS-path time under refinement, from above.

    The error is an overestimate in over 99 % of the states (a sampled control set and
    interpolation lose time; measured: 0.7 % under, by at most 1 %), the mean error falls by
    at least 2x from 21^2 x 12 to 41^2 x 24 (measured: 14.2 % -> 4.9 %), and on the finer
    grid it is under half the 13.6 % by which a turn-in-place model differs from the exact time.
    """
    coarse, fine = dubins_errors(lambda grid: solve_quiet(DubinsCar(), grid, Ball((0.0, 0.0), 0.5, dims=(0, 1)),
                                                          tol=1e-4), [(21, 12), (41, 24)])
    for rel, _ in (coarse, fine):  # the bias's sign: below 1 % of the states, and by at most 2 %, underestimated
        assert (rel < 0).mean() < 0.01 and rel.min() > -0.02
    assert np.abs(coarse[0]).mean() > 2.0 * np.abs(fine[0]).mean()
    assert np.abs(fine[0]).mean() < 0.5 * np.abs(fine[1]).mean()


def test_non_affine_model_uses_sampled_controls():
    """A model with the control inside a nonlinearity (heading as control) solves like isotropic motion."""
    from ttr_plugins.models.casadi_model import CasadiDynamics

    model = CasadiDynamics.from_expressions(
        states=["x", "y"], controls=["heading"], f=["cos(heading)", "sin(heading)"],
        control_lower=[-np.pi], control_upper=[np.pi], control_points_per_dim=33,
    )
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (41, 41))
    phi = solve_quiet(model, grid, Ball((0.0, 0.0), 0.3), control_samples=33)
    err = np.abs(phi.values.ravel() - isotropic_ttr(grid.states(), np.zeros(2), 0.3))
    assert err.mean() < 0.01


def test_constraint_boundary_forbids_leaving_the_grid():
    """With boundary='constraint', states that must leave the grid are unreachable (inf)."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (41, 41))
    # the double integrator at x = 1 moving right at full speed cannot stop before leaving
    phi = solve_quiet(DoubleIntegrator(), grid, Ball((0.0, 0.0), 0.1), boundary="constraint")
    clamped = solve_quiet(DoubleIntegrator(), grid, Ball((0.0, 0.0), 0.1))
    assert np.isinf(phi.values[-1, -1])
    assert np.isfinite(clamped.values[-1, -1])
    finite = np.isfinite(phi.values)
    assert (phi.values[finite] >= clamped.values[finite] - 1e-9).all()


def test_float32_close_to_float64():
    """dtype='float32' gives the float64 answer to single precision."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (25, 25))
    a = SOLVER.solve(Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), tol=1e-4)
    b = SOLVER.solve(Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), tol=1e-4, dtype="float32")
    np.testing.assert_allclose(a.values, b.values, atol=1e-4)


def test_cap_warns_and_progress_reports():
    """Hitting max_iterations warns; progress is called once per iteration with its residual."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (25, 25))
    seen = []
    with pytest.warns(NotConvergedWarning, match="max_iterations=3"):
        SOLVER.solve(Isotropic(dim=2), grid, Ball((0.0, 0.0), 0.2), max_iterations=3, progress=seen.append)
    assert [p.iteration for p in seen] == [1, 2, 3]
    assert all(p.residual > 0 for p in seen)


def test_ball_controls_sample_the_sphere():
    """Ball control sets are sampled on the sphere (plus the centre), never outside it."""
    samples = control_set_samples(Isotropic(dim=2, max_speed=2.0), 9)
    norms = np.linalg.norm(samples, axis=1)
    assert np.isclose(norms.max(), 2.0) and (norms <= 2.0 + 1e-12).all() and len(samples) > 16


@pytest.mark.parametrize(
    ("setting", "value"),
    [("cfl", 0.0), ("tol", -1.0), ("max_iterations", 0), ("boundary", "wrap"), ("dtype", "int8"),
     ("control_samples", 1), ("evaluation_steps", -1), ("goal_boundary", "soft")],
)
def test_bad_settings_raise(setting, value):
    """Each invalid setting raises SolverError naming it."""
    with pytest.raises(SolverError, match=setting):
        SOLVER.solve(Isotropic(dim=1), Grid((-1.0,), (1.0,), (11,)), Ball((0.0,), 0.2), **{setting: value})


def test_unavailable_device_raises():
    """A device torch cannot use raises SolverError naming it."""
    if torch.cuda.is_available():
        pytest.skip("a CUDA device exists here")
    with pytest.raises(SolverError, match="cuda"):
        SOLVER.solve(Isotropic(dim=1), Grid((-1.0,), (1.0,), (11,)), Ball((0.0,), 0.2), device="cuda")
