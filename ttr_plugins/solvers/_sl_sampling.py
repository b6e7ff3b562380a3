"""The dynamics sampled for the semi-Lagrangian solver, and the landing offsets built from them.

:func:`sample_on_slab` finds the stencil classes (from the model's declared
:meth:`~ttr_core.dynamics.Dynamics.state_dependence`, or from samples of ``f`` on
every cell) and samples ``f`` on their slab; :func:`landing_offsets` turns the
samples into each class's landing offsets and steps.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np

from ttr_core.dynamics import (
    ControlAffineDynamics,
    Dynamics,
    checked_state_dependence,
    sampled_derivatives,
)
from ttr_core.grid import Grid
from ttr_plugins.solvers import _sl_stencils as stencils
from ttr_plugins.solvers._sl_classes import Slab, StencilClasses, invariant_axes

PARALLEL_KERNELS = threading.Lock()
"""Serializes the numba ``parallel=True`` kernels across threads: decomposed models solve
their subsystems in parallel, and numba's threading layers are not all safe for concurrent launches."""


@dataclass(frozen=True)
class DynamicsSamples:
    """``f`` sampled on ``M`` cells (the whole grid or a slab), in the form the compiled kernels read.

    Attributes:
        mode: 0 for control-affine ``f0 + G a``, 2 for ``f`` per sampled control.
        f0: drift, shape ``(M, n)`` (mode 0; else a dummy).
        G: control Jacobian, shape ``(M, n, m)`` (mode 0; else a dummy).
        F: ``f(s, a_k)``, shape ``(M, K, n)`` (mode 2; else a dummy).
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
    interpolated from its grid samples, and ``tau`` then rescaled by ``1 + O(tau)`` so
    that the fastest dimension still moves exactly ``cfl`` cells: second order in
    ``tau``, which on the Dubins benchmark cuts the mean error from 1.8 %
    (``"euler"``) to 0.5 %.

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
    with PARALLEL_KERNELS:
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
    declared = checked_state_dependence(model)
    full = DynamicsSamples.of(model, states, controls) if declared is None else None
    invariant = invariant_axes(grid, full.fields if full is not None else [], margin=window, dependence=declared)
    classes = StencilClasses.of(grid, invariant)
    slab = Slab.of(grid, classes, window)
    samples = full.restrict(grid, slab) if full is not None else DynamicsSamples.of(model, slab.states(grid), controls)
    return invariant, classes, slab, samples
