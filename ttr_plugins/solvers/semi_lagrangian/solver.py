"""Gauss-Seidel semi-Lagrangian sweeping, compiled with numba: the fast solver.

The same fixed point as :mod:`~ttr_plugins.solvers.value_iteration`
(``phi(s) = min_a [tau + phi(s + tau f(s, a))]``), but swept in place over the
``2^d`` orderings like the Lax-Friedrichs solver, with per-control steps that
cross ``cfl`` cells, the cell's own weight solved exactly, one stencil per
translation class (:mod:`~ttr_plugins.solvers.semi_lagrangian.classes`), and exact
reader locking. See :mod:`ttr_plugins.solvers.semi_lagrangian.sweep` for the update,
edges and obstacles.

Unlike Lax-Friedrichs sweeping it has no artificial dissipation, so it neither
slows down on stiff models (the planar quadrotor's ``l / I_yy = 16.7``) nor
needs a second pass for accuracy on the Dubins benchmark.

Example:
    >>> from ttr_core.problem.sets import Ball
    >>> from ttr_plugins.models.simple import Isotropic
    >>> grid = Grid((-1.0,), (1.0,), (41,))
    >>> phi = SemiLagrangianSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
    >>> round(float(phi(np.array([0.8]))), 6)
    0.8
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.cells import FREE, initial_values
from ttr_core.problem.dynamics import Dynamics
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Set
from ttr_core.solve.solver import Solver, check_setting
from ttr_plugins.solvers.sampled_dynamics import control_set_samples
from ttr_plugins.solvers.semi_lagrangian.classes import dilate
from ttr_plugins.solvers.semi_lagrangian.landing import landing_offsets, sample_on_slab
from ttr_plugins.solvers.semi_lagrangian.stencils import REBUILD, StencilTables
from ttr_plugins.solvers.semi_lagrangian.sweep import Landing, SemiLagrangianRun


@dataclass(frozen=True)
class SemiLagrangianSettings:
    """Settings of :class:`SemiLagrangianSolver`.

    Attributes:
        cfl: each control's step crosses this fraction of a cell along its
            fastest dimension; at most 1 keeps landing stencils inside the
            3^d block (required by locking and the obstacle rule).
        tol: convergence tolerance on the max change in a sweep; also the lock threshold.
        max_sweeps: cap; hitting it warns with :class:`~ttr_core.errors.NotConvergedWarning`.
        control_samples: points per control dimension; None (the default): 3 (corners and
            centre) for box-constrained control-affine models, else the model's
            ``control_points_per_dim`` (11 unless the model says otherwise).
        goal_boundary: ``"subcell"`` (signed arrival times in goal cells at the
            goal's edge) or ``"staircase"``.
        locking: after a cell changes, unlock exactly the cells whose stencils read it
            (``"readers"``, from the reversed class stencils; the default ``"auto"``), its
            whole ``3^d`` ``"block"``, or only its ``2 d`` neighbours along the ``"axes"``
            (then a sweep over every cell verifies convergence). Without precomputed
            stencils ``"readers"`` falls back to block up to 3-D and axes above.
        stencil_memory_mb: precompute every cell's landing stencils when they fit
            in this many MiB (several times faster per sweep); else recompute them. When
            twice the tables fit, a mirrored copy lets the sweeps down the last axis read
            them forward (about 2x faster on those sweeps, the same results).
        integrator: landing points by ``"rk2"`` (explicit midpoint, default) or ``"euler"``.
        taint_tol: a cell whose interpolated paths end in never-reached cells with more
            than this probability is reported unreachable (inf).
    """

    cfl: float = 1.0
    tol: float = 1e-6
    max_sweeps: int = 500
    control_samples: int | None = None
    goal_boundary: str = "subcell"
    stencil_memory_mb: float = 2048.0
    integrator: str = "rk2"
    taint_tol: float = 0.5
    locking: str = "auto"

    def __post_init__(self) -> None:
        check_setting("locking", self.locking, ("auto", "readers", "block", "axes"))
        check_setting("integrator", self.integrator, ("rk2", "euler"))
        check_setting("cfl", self.cfl, 0 < self.cfl <= 4, "in (0, 4]")
        check_setting("tol", self.tol, self.tol > 0, "positive")
        check_setting("max_sweeps", self.max_sweeps, self.max_sweeps >= 1, "at least 1")
        samples = self.control_samples
        check_setting("control_samples", samples, samples is None or samples >= 2, "at least 2 (or None)")
        check_setting("goal_boundary", self.goal_boundary, ("subcell", "staircase"))


class SemiLagrangianSolver(Solver):
    """Gauss-Seidel semi-Lagrangian sweeping for ``max_a {-grad(phi) . f - 1} = 0`` (numba).

    The setup kernels and the sweeps are serial and release the GIL, so the subsystems of
    a decomposed model are solved in parallel threads (``parallel_subsystems``).
    """

    name: ClassVar[str] = "semi_lagrangian"
    Settings: ClassVar[type] = SemiLagrangianSettings
    parallel_subsystems: ClassVar[bool] = True

    def _start(self, model: Dynamics, grid: Grid, goal: Set, states: np.ndarray, status: np.ndarray,
               settings: SemiLagrangianSettings) -> SemiLagrangianRun:
        controls = control_set_samples(model, settings.control_samples)
        radius = int(np.ceil(settings.cfl))
        # stage 1-2: stencil classes, f on their slab, and where each control lands
        invariant, classes, slab, samples = sample_on_slab(model, grid, states, controls, window=radius + 1)
        delta, step = landing_offsets(samples, slab, grid.spacing, controls, settings.cfl, settings.integrator)
        del samples
        phi = initial_values(model, grid, goal, states, status, settings.goal_boundary == "subcell")
        # stage 3: the stencil tables and reader lists
        tables = StencilTables.build(grid, status, classes, invariant, delta, step, radius, settings.stencil_memory_mb)
        locking = settings.locking if settings.locking != "auto" else "readers"
        if locking == "readers" and tables.precomputed:  # cells that rebuild their stencils have no reader lists
            near_rebuild = dilate(grid, (tables.cell_row == REBUILD) & (status == FREE), radius)
        else:  # every cell unlocks its block (or axes)
            near_rebuild = np.ones(grid.size, dtype=np.bool_)
            locking = locking if locking != "readers" else ("block" if grid.ndim <= 3 else "axes")
        stats = {"controls": len(controls), "precomputed_stencils": tables.precomputed,
                 "stencil_classes": classes.count, "invariant_axes": [k for k, inv in enumerate(invariant) if inv]}
        # stage 4: the sweeps
        return SemiLagrangianRun(phi, status, grid.kernel_layout(), Landing(classes.class_strides, delta, step),
                                 tables, near_rebuild, locking, radius, settings.tol, settings.max_sweeps,
                                 settings.taint_tol, stats)
