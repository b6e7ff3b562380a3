"""Gauss-Seidel semi-Lagrangian sweeping, compiled with numba: the fast solver.

The same fixed point as :mod:`~ttr_plugins.solvers.value_iteration`
(``phi(s) = min_a [tau + phi(s + tau f(s, a))]``), but swept in place over the
``2^d`` orderings like the Lax-Friedrichs solver, with per-control steps that
cross one cell, the cell's own weight solved exactly, and locking. See
:mod:`ttr_plugins.solvers._sl_kernels` for the update, edges and obstacles.

Unlike Lax-Friedrichs sweeping it has no artificial dissipation, so it neither
slows down on stiff models (the planar quadrotor's ``l / I_yy = 16.7``) nor
needs a second pass for accuracy on the Dubins benchmark.

Example:
    >>> from ttr_core.sets import Ball
    >>> from ttr_plugins.models.simple import Isotropic
    >>> grid = Grid((-1.0,), (1.0,), (41,))
    >>> phi = SemiLagrangianSolver().solve(Isotropic(dim=1), grid, Ball((0.0,), 0.05))
    >>> round(float(phi(np.array([0.8]))), 6)
    0.8
"""

from __future__ import annotations

import itertools
import threading
import warnings
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.dynamics import ControlAffineDynamics, Dynamics, sampled_derivatives
from ttr_core.errors import NotConvergedWarning
from ttr_core.grid import Grid
from ttr_core.sets import Set
from ttr_core.solver import ProgressCallback, SolveProgress, Solver, check_setting
from ttr_core.ttr import TTRFunction
from ttr_plugins.solvers import _lf_kernels as lf
from ttr_plugins.solvers import _sl_kernels as kernels
from ttr_plugins.solvers import _sl_stencils as stencils
from ttr_plugins.solvers._common import cell_status, control_set_samples, goal_extension
from ttr_plugins.solvers._sl_classes import (
    Slab,
    StencilClasses,
    dilate,
    invariant_axes,
    regular_cells,
)

_PARALLEL_KERNELS = threading.Lock()
"""Serializes the numba ``parallel=True`` kernels across threads (see SemiLagrangianSolver)."""


@dataclass(frozen=True)
class SemiLagrangianSettings:
    """Settings of :class:`SemiLagrangianSolver`.

    Attributes:
        cfl: each control's step crosses this fraction of a cell along its
            fastest dimension; at most 1 keeps landing stencils inside the
            3^d block (required by locking and the obstacle rule).
        tol: convergence tolerance on the max change in a sweep; also the lock threshold.
        max_sweeps: cap; hitting it warns with :class:`~ttr_core.errors.NotConvergedWarning`.
        control_samples: points per control dimension; default 3 (corners and
            centre) for box-constrained control-affine models, else 11.
        goal_boundary: ``"subcell"`` (signed arrival times in goal cells at the
            goal's edge) or ``"staircase"``.
        locking: after a cell changes, unlock exactly the cells whose stencils read it
            (``"readers"``, from the reversed class stencils; the default ``"auto"``), its
            whole ``3^d`` ``"block"``, or only its ``2 d`` neighbours along the ``"axes"``
            (then a sweep over every cell verifies convergence). Without precomputed
            stencils ``"readers"`` falls back to block up to 3-D and axes above.
        stencil_memory_mb: precompute every cell's landing stencils when they fit
            in this many MiB (several times faster per sweep); else recompute them.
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


@dataclass(frozen=True)
class DynamicsSamples:
    """``f`` sampled on every grid cell, in the form the compiled kernels read.

    Attributes:
        mode: 0 for control-affine ``f0 + G a``, 2 for ``f`` per sampled control.
        f0: drift, shape ``(N, n)`` (mode 0; else a dummy).
        G: control Jacobian, shape ``(N, n, m)`` (mode 0; else a dummy).
        F: ``f(s, a_k)``, shape ``(N, K, n)`` (mode 2; else a dummy).
    """

    mode: int
    f0: np.ndarray
    G: np.ndarray
    F: np.ndarray

    @classmethod
    def of(cls, model: Dynamics, states: np.ndarray, controls: np.ndarray) -> DynamicsSamples:
        """Samples of ``model`` at ``states`` ``(N, n)`` for ``controls`` ``(K, m)``."""
        n = states.shape[1]
        if isinstance(model, ControlAffineDynamics):
            f0 = np.ascontiguousarray(model.drift(states), dtype=float)
            G = np.ascontiguousarray(model.control_jacobian(states), dtype=float)
            return cls(0, f0, G, np.zeros((1, 1, n)))
        F = np.ascontiguousarray(sampled_derivatives(model, states, controls), dtype=float)
        return cls(2, np.zeros((1, n)), np.zeros((1, n, 1)), F)

    @property
    def fields(self) -> list[np.ndarray]:
        """The per-cell arrays, each with one row per cell."""
        return [self.f0, self.G] if self.mode == 0 else [self.F]

    def restrict(self, grid: Grid, slab: Slab) -> DynamicsSamples:
        """The samples of the slab's cells only."""
        if self.mode == 0:
            return DynamicsSamples(0, slab.restrict(grid, self.f0), slab.restrict(grid, self.G), self.F)
        return DynamicsSamples(2, self.f0, self.G, slab.restrict(grid, self.F))


def landing_offsets(
    samples: DynamicsSamples, slab: Slab, spacing: tuple[float, ...], controls: np.ndarray, cfl: float, integrator: str
) -> tuple[np.ndarray, np.ndarray]:
    """Where each control carries each class representative in one step, as offsets in index units.

    The step ``tau = cfl / max_i (|f_i(s, a)| / h_i)`` crosses ``cfl`` cells along
    the fastest dimension. ``"rk2"`` is the explicit midpoint rule,
    ``y = s + tau f(s + tau/2 f(s, a), a)``, with ``f`` at the half-step point
    interpolated from its grid samples: second order in ``tau``, which on the
    Dubins benchmark cuts the mean error from 1.8 % (``"euler"``) to 0.5 %.

    Args:
        samples: the dynamics sampled on the slab.
        slab: the sampled part of the grid, with the representatives.
        spacing: the grid spacing, ``(n,)``.
        controls: the control sample, shape ``(K, m)``.
        cfl: cells crossed per step.
        integrator: ``"euler"`` or ``"rk2"``.

    Returns:
        ``(delta, step)``: shapes ``(C, K, n)`` (index units, at most ``cfl`` in
        magnitude) and ``(C, K)`` (inf where the control does not move the state).
    """
    delta = np.empty((len(slab.rep_cells), len(controls), len(spacing)))
    step = np.empty((len(slab.rep_cells), len(controls)))
    with _PARALLEL_KERNELS:
        stencils.build_landing(
            slab.rep_cells, slab.shape, slab.strides, slab.periodic, np.asarray(spacing, dtype=float), samples.mode,
            samples.f0, samples.G, np.ascontiguousarray(controls, dtype=float), samples.F, float(cfl),
            integrator == "rk2", delta, step,
        )  # fmt: skip
    return delta, step


def sample_on_slab(
    model: Dynamics, grid: Grid, states: np.ndarray, controls: np.ndarray, window: int
) -> tuple[tuple[bool, ...], StencilClasses, Slab, DynamicsSamples]:
    """The invariant axes, the stencil classes, and ``f`` sampled on their slab.

    A model that declares :meth:`~ttr_core.dynamics.Dynamics.state_dependence` is
    evaluated on the slab only; otherwise on every cell, and the invariant axes
    are those along which the samples are exactly constant.
    """
    declared = model.state_dependence()
    if declared is None:
        full = DynamicsSamples.of(model, states, controls)
        invariant = invariant_axes(grid, full.fields, margin=window)
    else:
        invariant = tuple(k not in declared and m >= 2 * window + 1 for k, m in enumerate(grid.shape))
    classes = StencilClasses.of(grid, invariant)
    slab = Slab.of(grid, classes, window)
    samples = full.restrict(grid, slab) if declared is None else DynamicsSamples.of(model, slab.states(grid), controls)
    return invariant, classes, slab, samples


def _stencil_arrays(rows: int, n_controls: int, n: int, index_dtype: type) -> tuple[np.ndarray, ...]:
    """Empty stencil tables for ``rows`` cells or classes: corner indices and weights ``(rows, K, 2^n)``,
    corner counts and normalised steps ``(rows, K)``."""
    return (
        np.zeros((rows, n_controls, 2**n), dtype=index_dtype),
        np.zeros((rows, n_controls, 2**n)),
        np.zeros((rows, n_controls), dtype=np.int32),
        np.full((rows, n_controls), np.inf),
    )


def _trimmed(index: np.ndarray, weight: np.ndarray, nnz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stencil tables cut to the widest stencil in use (often ``2^(n-1)``: the fastest dimension lands
    on a grid line), so that each visit streams half the memory."""
    width = max(int(nnz.max(initial=0)), 1)
    return np.ascontiguousarray(index[:, :, :width]), np.ascontiguousarray(weight[:, :, :width])


class SemiLagrangianSolver(Solver):
    """Gauss-Seidel semi-Lagrangian sweeping for ``max_a {-grad(phi) . f - 1} = 0`` (numba).

    The sweeps release the GIL, so the subsystems of a decomposed model are solved in
    parallel threads (``parallel_subsystems``); the multi-threaded setup kernels run one
    at a time, since numba's threading layers are not all safe for concurrent launches.
    """

    name: ClassVar[str] = "semi_lagrangian"
    Settings: ClassVar[type] = SemiLagrangianSettings
    parallel_subsystems: ClassVar[bool] = True

    def _solve(
        self,
        model: Dynamics,
        grid: Grid,
        goal: Set,
        obstacles: Set | None,
        settings: SemiLagrangianSettings,
        progress: ProgressCallback | None,
    ) -> TTRFunction:
        states = grid.states()
        status = cell_status(grid, states, goal, obstacles)
        controls = control_set_samples(model, settings.control_samples)
        n, n_controls = grid.ndim, len(controls)
        radius = int(np.ceil(settings.cfl))
        invariant, classes, slab, samples = sample_on_slab(model, grid, states, controls, window=radius + 1)
        delta, step = landing_offsets(samples, slab, grid.spacing, controls, settings.cfl, settings.integrator)
        del samples
        phi = np.where(status == lf.GOAL, 0.0, lf.BIG)
        if settings.goal_boundary == "subcell":
            phi[status == lf.GOAL] = goal_extension(model, grid, goal, states, status)
        del states
        free = status == lf.FREE
        active = free.copy()
        taint = np.where(free, 1.0, 0.0)
        shape = np.asarray(grid.shape, dtype=np.int64)
        strides = np.asarray(grid.strides, dtype=np.int64)
        periodic = np.asarray(grid.is_periodic, dtype=np.bool_)
        orderings = [np.array(o, dtype=np.bool_) for o in itertools.product((True, False), repeat=n)]
        offset_dtype = np.int32 if grid.size < 2**31 else np.int64
        entry_bytes = n_controls * (2**n * (np.dtype(offset_dtype).itemsize + 8) + 12)
        budget = settings.stencil_memory_mb * 2**20
        precomputed = classes.count * entry_bytes <= budget
        cell_row = np.full(grid.size, kernels.REBUILD, dtype=np.int32)
        corner_off, corner_w, nnz, tau = _stencil_arrays(classes.count if precomputed else 0, n_controls, n, offset_dtype)
        cell_idx, cell_w, cell_nnz, cell_tau = _stencil_arrays(0, n_controls, n, offset_dtype)
        dep_start, dep_off = np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64)
        reader_start, readers = np.zeros(grid.size + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
        if precomputed:
            with _PARALLEL_KERNELS:
                stencils.build_class_stencils(classes.rep_cells, shape, strides, periodic, delta, step,
                                              corner_off, corner_w, nnz, tau)  # fmt: skip
            corner_off, corner_w = _trimmed(corner_off, corner_w, nnz)
            regular = regular_cells(grid, status == lf.OBSTACLE, invariant, margin=radius, radius=radius)
            cell_row[regular] = kernels.CLASS
            own = np.flatnonzero(~regular & free)
            if (classes.count + len(own)) * entry_bytes <= budget:
                cell_idx, cell_w, cell_nnz, cell_tau = _stencil_arrays(len(own), n_controls, n, offset_dtype)
                with _PARALLEL_KERNELS:
                    stencils.build_cell_stencils(own, shape, strides, periodic, classes.class_strides, status, delta,
                                                 step, cell_idx, cell_w, cell_nnz, cell_tau)  # fmt: skip
                cell_idx, cell_w = _trimmed(cell_idx, cell_w, cell_nnz)
                cell_row[own] = np.arange(len(own), dtype=np.int32)
                reader_start, readers = stencils.build_cell_readers(own, cell_idx, cell_nnz, grid.size)
            dep_start, dep_off = stencils.build_dependents(classes.rep_cells, shape, classes.class_strides,
                                                           corner_off, nnz)  # fmt: skip
        locking = settings.locking if settings.locking != "auto" else "readers"
        if locking == "readers" and precomputed:  # cells that rebuild their stencils have no reader lists
            near_rebuild = dilate(grid, (cell_row == kernels.REBUILD) & free, radius)
        else:  # every cell unlocks its block (or axes)
            near_rebuild = np.ones(grid.size, dtype=np.bool_)
            locking = locking if locking != "readers" else ("block" if n <= 3 else "axes")
        converged, change, verifying = False, float("inf"), False
        for sweep in range(1, settings.max_sweeps + 1):
            change = kernels.sweep(
                phi, taint, status, active, cell_row, near_rebuild, shape, strides, periodic, classes.class_strides,
                delta, step, corner_off, corner_w, nnz, tau, cell_idx, cell_w, cell_nnz, cell_tau, dep_start, dep_off,
                reader_start, readers, orderings[(sweep - 1) % len(orderings)], settings.tol, radius,
                locking == "axes",
            )  # fmt: skip
            if progress is not None:
                progress(SolveProgress(sweep, float(change), settings.max_sweeps, "semi-Lagrangian"))
            if not active.any():
                if locking != "axes" or (verifying and change <= settings.tol):
                    converged = True
                    break
                # axis locking can miss a diagonal dependant: verify with one sweep over every cell
                active[:] = free
                verifying = True
            else:
                verifying = False
        if not converged:
            warnings.warn(
                f"semi_lagrangian did not converge in max_sweeps={settings.max_sweeps} sweeps "
                f"(last max change {change:.3g} > tol {settings.tol:g}); raise max_sweeps or tol",
                NotConvergedWarning,
                stacklevel=3,
            )
        # phi = legit part + taint * BIG (the update is linear). Read the scheme as a Markov chain:
        # taint is the chance of ending in a never-reached cell, so a cell is unreachable when that
        # chance exceeds taint_tol, and otherwise its time is the legit part given it does not.
        tainted = taint > settings.taint_tol
        phi = (phi - taint * lf.BIG) / np.maximum(1.0 - taint, 1e-12)
        phi[status == lf.GOAL] = 0.0
        values = np.where(tainted | (status == lf.OBSTACLE), np.inf, phi)
        stats = {"sweeps": sweep, "controls": n_controls, "precomputed_stencils": precomputed,
                 "stencil_classes": classes.count, "invariant_axes": [k for k, inv in enumerate(invariant) if inv]}
        return TTRFunction(values.reshape(grid.shape), grid, {"solve_stats": stats})
