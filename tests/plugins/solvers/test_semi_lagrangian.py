"""Accuracy and behaviour of the numba Gauss-Seidel semi-Lagrangian solver."""

import functools
import warnings

import numpy as np
import pytest

from tests.plugins.solvers import solve_ignoring_convergence
from tests.references import (
    dubins_disk_ttr,
)
from ttr_core.errors import NotConvergedWarning, SolverError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.quadrotor import PlanarQuadrotor
from ttr_plugins.models.simple import Isotropic
from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver

SOLVER = SemiLagrangianSolver()


solve_quiet = functools.partial(solve_ignoring_convergence, SOLVER)


def test_rk2_beats_euler_on_dubins():
    """Midpoint landing points are several times more accurate than Euler on the curved Dubins paths."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (51, 51, 32), periodic=(2,))
    goal = Ball((0.0, 0.0), 0.5, dims=(0, 1))
    s = grid.states()
    mask = (np.abs(s[:, 0]) <= 3.5) & (np.abs(s[:, 1]) <= 3.5) & (np.hypot(s[:, 0], s[:, 1]) > 2.5)
    exact = dubins_disk_ttr(s[mask], 0.5)
    errors = {}
    for integrator in ("rk2", "euler"):
        phi = solve_quiet(DubinsCar(), grid, goal, tol=1e-3, integrator=integrator)
        errors[integrator] = (np.abs(phi.values.ravel()[mask] - exact) / exact).mean()
    assert errors["rk2"] < 0.015
    assert errors["euler"] > 2 * errors["rk2"]


@pytest.mark.parametrize("integrator", ["rk2", "euler"])
@pytest.mark.parametrize("cfl", [1.0, 2.0])
def test_class_stencils_and_streamed_stencils_agree(integrator, cfl):
    """Stencils shared by a translation class and stencils rebuilt at each visit give bit-identical results."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 21, 12), periodic=(2,))
    goal, wall = Ball((0.0, 0.0), 0.6, dims=(0, 1)), Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1))
    settings = {"integrator": integrator, "cfl": cfl, "locking": "block"}  # the streamed path has no readers
    fast = SOLVER.solve(DubinsCar(), grid, goal, wall, **settings)
    slow = SOLVER.solve(DubinsCar(), grid, goal, wall, stencil_memory_mb=0, **settings)
    fast_stats, slow_stats = fast.metadata["solve_stats"], slow.metadata["solve_stats"]
    assert fast_stats["precomputed_stencils"] and not slow_stats["precomputed_stencils"]
    assert fast_stats["invariant_axes"] == [0, 1] and fast_stats["stencil_classes"] == 12
    np.testing.assert_array_equal(fast.values, slow.values)


class _UndeclaredDubins(DubinsCar):
    """The Dubins car without its declared state dependence: the solver must find the invariance itself."""

    def state_dependence(self):
        return None


class _MudDubins(DubinsCar):
    """A Dubins car that drives at half speed for x > 1: its dynamics depend on x."""

    def drift(self, states):
        return super().drift(states) * np.where(states[:, :1] > 1.0, 0.5, 1.0)

    def state_dependence(self):
        return None


def test_found_and_declared_invariance_give_the_same_solve():
    """Detecting the invariant axes from samples on every cell and trusting the declaration agree bit for bit."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 21, 12), periodic=(2,))
    goal = Ball((0.0, 0.0), 0.6, dims=(0, 1))
    declared = SOLVER.solve(DubinsCar(), grid, goal)
    found = SOLVER.solve(_UndeclaredDubins(), grid, goal)
    assert found.metadata["solve_stats"]["invariant_axes"] == [0, 1]
    np.testing.assert_array_equal(found.values, declared.values)


def test_dynamics_that_vary_along_an_axis_are_not_shared_along_it():
    """A speed that changes with x keeps x out of the invariant axes, and shared stencils still match rebuilt ones."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 21, 12), periodic=(2,))
    goal = Ball((0.0, 0.0), 0.6, dims=(0, 1))
    fast = SOLVER.solve(_MudDubins(), grid, goal, locking="block")
    slow = SOLVER.solve(_MudDubins(), grid, goal, locking="block", stencil_memory_mb=0)
    assert fast.metadata["solve_stats"]["invariant_axes"] == [1]
    np.testing.assert_array_equal(fast.values, slow.values)
    # the slow half of the plane takes longer to cross than the mirror-image fast half
    assert phi_at(fast, (3.0, 0.0, np.pi)) > phi_at(fast, (-3.0, 0.0, 0.0)) + 1.0


def phi_at(phi, state):
    return float(phi(np.array(state)))


@pytest.mark.parametrize("dependence", [(3,), (2, 2), ("theta",), (0.5,), 2])
def test_a_malformed_state_dependence_is_named(dependence):
    """A state_dependence that is not distinct indices in range gets one error naming the model and the value."""

    class Declared(DubinsCar):
        def state_dependence(self):
            return dependence

    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (11, 11, 8), periodic=(2,))
    with pytest.raises(SolverError, match=r"Declared.state_dependence\(\) returned .*0\.\.2"):
        SOLVER.solve(Declared(), grid, Ball((0.0, 0.0), 1.0, dims=(0, 1)))


def test_class_stencils_agree_for_a_sampled_control_model():
    """A non-affine CasADi model (f per sampled control) shares stencils along the axis its f ignores."""
    from ttr_plugins.models.casadi_model import CasadiDynamics

    model = CasadiDynamics.from_expressions(
        states=["x", "y"], controls=["u"], f=["cos(u)", "sin(u) + 0.1*x"], control_lower=[-1.5],
        control_upper=[1.5], control_points_per_dim=21,
    )  # fmt: skip
    grid, goal = Grid((-2.0, -2.0), (2.0, 2.0), (41, 41)), Ball((0.0, 0.0), 0.3)
    fast = SOLVER.solve(model, grid, goal, locking="block")
    slow = SOLVER.solve(model, grid, goal, locking="block", stencil_memory_mb=0)
    assert fast.metadata["solve_stats"]["invariant_axes"] == [1]
    np.testing.assert_array_equal(fast.values, slow.values)


def _quadrotor_x_subsystem():
    """The stiff (x, v_x, psi, omega) quadrotor subsystem on a small grid, with its goal box."""
    from ttr_core.problem.decomposed_model import Decomposed

    quad = Decomposed(PlanarQuadrotor(), PlanarQuadrotor.default_subsystems).subsystem_model(0)
    grid = Grid((0.0, -3.0, -np.pi / 2, -6.0), (5.0, 3.0, np.pi / 2, 6.0), (11, 9, 11, 9))
    return quad, grid, Box((3.5, 0.45), (4.5, 1.05), dims=(0, 2))


def test_class_stencils_agree_on_the_quadrotor_subsystem():
    """On the 4-D quadrotor subsystem (invariant in x only) shared and rebuilt stencils agree bit for bit."""
    quad, grid, goal = _quadrotor_x_subsystem()
    settings = {"tol": 1e-3, "control_samples": 2, "locking": "axes"}
    fast = solve_quiet(quad, grid, goal, **settings)
    slow = solve_quiet(quad, grid, goal, stencil_memory_mb=0, **settings)
    assert fast.metadata["solve_stats"]["invariant_axes"] == [0]
    np.testing.assert_array_equal(fast.values, slow.values)


def test_stiff_quadrotor_subsystem_converges():
    """On the stiff (x, v_x, psi, omega) quadrotor subsystem the solve converges with finite values."""
    quad, grid, goal = _quadrotor_x_subsystem()
    with warnings.catch_warnings():
        warnings.simplefilter("error", NotConvergedWarning)
        phi = SOLVER.solve(quad, grid, goal, tol=1e-3, control_samples=2)
    assert phi.metadata["solve_stats"]["sweeps"] < 100
    values = phi.values.ravel()
    assert np.isfinite(values).mean() > 0.99
    # hovering next to the goal at the goal's pitch is quicker than starting 3 m away
    assert phi(np.array([3.0, 0.0, 0.75, 0.0])) < phi(np.array([0.5, 0.0, 0.75, 0.0]))


def test_solve_is_deterministic():
    """The same input gives bit-identical output."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 21, 12), periodic=(2,))
    a = SOLVER.solve(DubinsCar(), grid, Ball((0.0, 0.0), 0.6, dims=(0, 1)))
    b = SOLVER.solve(DubinsCar(), grid, Ball((0.0, 0.0), 0.6, dims=(0, 1)))
    assert a.content_hash == b.content_hash


def test_cap_warns_and_progress_reports():
    """Hitting max_sweeps warns; progress is called once per sweep."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (21, 21, 12), periodic=(2,))
    seen = []
    with pytest.warns(NotConvergedWarning, match="max_sweeps=2"):
        SOLVER.solve(DubinsCar(), grid, Ball((0.0, 0.0), 0.6, dims=(0, 1)), max_sweeps=2, progress=seen.append)
    assert [p.iteration for p in seen] == [1, 2]


@pytest.mark.parametrize(
    ("setting", "value"),
    [("cfl", 0.0), ("cfl", 5.0), ("tol", -1.0), ("max_sweeps", 0), ("control_samples", 1),
     ("goal_boundary", "soft"), ("integrator", "rk4"), ("locking", "none")],
)
def test_bad_settings_raise(setting, value):
    """Each invalid setting raises SolverError naming it."""
    with pytest.raises(SolverError, match=setting):
        SOLVER.solve(Isotropic(dim=1), Grid((-1.0,), (1.0,), (11,)), Ball((0.0,), 0.2), **{setting: value})


def test_states_that_must_hit_a_wall_are_unreachable_and_the_rest_bounded():
    """A Dubins car heading into a wall closer than its turning radius is inf; every finite value is sane."""
    grid = Grid((-3.0, -3.0, -np.pi), (3.0, 3.0, np.pi), (41, 41, 32), periodic=(2,))
    wall = Box((2.0, -3.5), (3.5, 3.5), dims=(0, 1))  # x >= 2 is blocked
    phi = SOLVER.solve(DubinsCar(), grid, Ball((-1.0, 0.0), 0.5, dims=(0, 1)), wall, tol=1e-4)
    ix, iy = 33, 20  # the last free column x = 1.95, at y = 0
    assert np.isinf(phi.values[ix, iy, 16])  # facing the wall (theta = 0)
    assert np.isfinite(phi.values[ix, iy, 0])  # same place, facing away (theta = -pi)
    assert phi(np.array([1.95, 0.0, 0.0])) == phi.cap  # lookups of unreachable states return the cap
    finite = phi.values[np.isfinite(phi.values)]
    assert finite.max() < 20.0  # no value built from the never-reached cells' BIG


@pytest.mark.parametrize("locking", ["axes", "readers"])
def test_locking_modes_converge_to_the_block_locking_answer(locking):
    """Unlocking only the readers of a changed cell, or its axis neighbours (then verifying), reaches the
    fixed point that unlocking its whole block reaches, also around an obstacle."""
    grid = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (31, 31, 16), periodic=(2,))
    goal, wall = Ball((0.0, 0.0), 0.6, dims=(0, 1)), Box((1.0, -2.0), (1.6, 2.0), dims=(0, 1))
    block = SOLVER.solve(DubinsCar(), grid, goal, wall, tol=1e-6, locking="block")
    other = SOLVER.solve(DubinsCar(), grid, goal, wall, tol=1e-6, locking=locking)
    np.testing.assert_allclose(other.values, block.values, atol=1e-4)


def test_parallel_subsystems_match_a_sequential_solve():
    """Subsystems solved in parallel threads give bit-identical components to a sequential solve."""
    from ttr_core.problem.decomposed_model import Decomposed

    quad = PlanarQuadrotor()
    grid = Grid((0.0, -3.0, 0.0, -3.0, -np.pi / 2, -6.0), (5.0, 3.0, 10.0, 3.0, np.pi / 2, 6.0), (9,) * 6)
    goal = Box((3.5, 8.5, 0.45), (4.5, 9.5, 1.05), dims=(0, 2, 4))
    split = Decomposed(quad, quad.default_subsystems)

    class Sequential(SemiLagrangianSolver):
        parallel_subsystems = False

    parallel = SOLVER.solve(split, grid, goal, tol=1e-3, control_samples=2)
    sequential = Sequential().solve(split, grid, goal, tol=1e-3, control_samples=2)
    for (_, a), (_, b) in zip(parallel.components, sequential.components, strict=True):
        np.testing.assert_array_equal(a.values, b.values)


def test_a_sweep_reports_the_cap_only_when_a_cell_is_reached_for_the_first_time(monkeypatch):
    """A cell whose value falls but stays above BIG/2 (its interpolated paths still end mostly in
    never-reached cells) reports its real change: before, every such fall read as BIG, so a solve
    with many such cells (the 5-D pitched quadrotor) said 'last max change 1e+06' forever."""
    from ttr_core.problem.cells import BIG
    from ttr_plugins.solvers.semi_lagrangian.sweep import SemiLagrangianRun

    seen = []  # (reported change, any cell crossed below BIG/2, any polluted cell fell while staying above)
    iterate = SemiLagrangianRun.iterate

    def watched(run, n):
        before = run.phi.copy()
        change, converged = iterate(run, n)
        crossed = np.any((before >= BIG / 2) & (run.phi < BIG / 2))
        polluted = np.any((before >= BIG / 2) & (run.phi < before) & (run.phi >= BIG / 2))
        seen.append((change, crossed, polluted))
        return change, converged

    monkeypatch.setattr(SemiLagrangianRun, "iterate", watched)
    grid = Grid((-3.0, -3.0, -np.pi), (3.0, 3.0, np.pi), (41, 41, 32), periodic=(2,))
    wall = Box((2.0, -3.5), (3.5, 3.5), dims=(0, 1))
    SOLVER.solve(DubinsCar(), grid, Ball((-1.0, 0.0), 0.5, dims=(0, 1)), wall, tol=1e-4)
    assert any(polluted and not crossed for _, crossed, polluted in seen)  # the case this test is about
    for change, crossed, _ in seen:
        assert (change == BIG) == crossed
