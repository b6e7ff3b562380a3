"""Stage 2 of a semi-Lagrangian solve: the dynamics sampled on the slab, and where each control lands.

:func:`sample_on_slab` finds the stencil classes (from the model's declared
:meth:`~ttr_core.problem.dynamics.Dynamics.state_dependence`, or from samples of ``f`` on
every cell) and samples ``f`` on their slab; :func:`landing_offsets` turns the
samples into each class's landing offsets and steps.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_core.artifact.interpolate import cell_corners, corner
from ttr_core.problem.dynamics import (
    Dynamics,
    checked_state_dependence,
)
from ttr_core.problem.grid import Grid
from ttr_core.threads import run_rows
from ttr_plugins.solvers.sampled_dynamics import SAMPLED, DynamicsSamples
from ttr_plugins.solvers.semi_lagrangian.classes import (
    Slab,
    StencilClasses,
    invariant_axes,
    unravel,
)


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
    rep_cells, h = slab.rep_cells, np.asarray(spacing, dtype=float)
    controls = np.ascontiguousarray(controls, dtype=float)
    run_rows(len(rep_cells), lambda a, b: build_landing(
        rep_cells[a:b], slab.shape, slab.strides, slab.periodic, h, samples.mode, samples.f0, samples.G, controls,
        samples.F, float(cfl), integrator == "rk2", delta[a:b], step[a:b],
    ))  # fmt: skip  # fmt: skip
    return delta, step


def sample_on_slab(
    model: Dynamics, grid: Grid, states: np.ndarray, controls: np.ndarray, window: int
) -> tuple[tuple[bool, ...], StencilClasses, Slab, DynamicsSamples]:
    """The invariant axes, the stencil classes, and ``f`` sampled on their slab.

    A model that declares :meth:`~ttr_core.problem.dynamics.Dynamics.state_dependence` is
    evaluated on the slab only; otherwise on every cell, and the invariant axes
    are those along which the samples are exactly constant.
    """
    declared = checked_state_dependence(model)
    full = DynamicsSamples.of(model, states, controls) if declared is None else None
    invariant = invariant_axes(grid, full.fields if full is not None else [], margin=window, dependence=declared)
    classes = StencilClasses.of(grid, invariant)
    slab = Slab.of(grid, classes, window)
    samples = (full.restricted(lambda field: slab.restrict(grid, field)) if full is not None
               else DynamicsSamples.of(model, slab.states(grid), controls))
    return invariant, classes, slab, samples


@numba.njit(cache=True, inline="always")
def _velocity_at(point, shape, strides, periodic, mode, f0, G, control, F, c, out, steps):
    """Multilinear interpolation of ``f(., a_c)`` at ``point`` (index units, ``(d,)``; overwritten)
    into ``out``, shape ``(d,)``; ``steps`` ``(d,)`` int64 is scratch."""
    d = shape.shape[0]
    for i in range(d):
        out[i] = 0.0
    base, _ = cell_corners(point, shape, strides, periodic, point, steps)
    for k in range(1 << d):
        idx, w = corner(k, base, point, steps)
        if w == 0.0:
            continue
        for i in range(d):
            if mode != SAMPLED:
                v = f0[idx, i]
                for j in range(control.shape[0]):
                    v += G[idx, i, j] * control[j]
            else:
                v = F[idx, c, i]
            out[i] += w * v


@numba.njit(cache=True, nogil=True)  # serial; run_rows splits the rows over threads
def build_landing(cells, shape, strides, periodic, h, mode, f0, G, controls, F, cfl, midpoint, delta, step):
    """Landing offsets ``delta`` ``(len(cells), K, d)`` (index units) and steps ``(len(cells), K)``.

    ``f(s, a)`` comes from grid samples: ``f0 + G a`` (affine modes) or ``F[:, k]``
    (``SAMPLED``). With ``midpoint``, the second stage evaluates ``f`` at the
    half-step point by multilinear interpolation of those samples (explicit
    midpoint rule, second order in the step); the step is then shortened where
    needed so that no offset exceeds ``cfl`` cells, which keeps every stencil
    inside the ``(2 ceil(cfl) + 1)^d`` block that locking watches.
    """
    d = shape.shape[0]
    n_controls = delta.shape[1]
    chunk = 256
    for block in range((cells.shape[0] + chunk - 1) // chunk):
        cur = np.empty(d, dtype=np.int64)
        v = np.empty(d)
        mid = np.empty(d)
        steps = np.empty(d, dtype=np.int64)
        for row in range(block * chunk, min((block + 1) * chunk, cells.shape[0])):
            flat = cells[row]
            unravel(flat, shape, cur)
            for c in range(n_controls):
                rate = 0.0
                for i in range(d):
                    if mode != SAMPLED:
                        x = f0[flat, i]
                        for j in range(controls.shape[1]):
                            x += G[flat, i, j] * controls[c, j]
                    else:
                        x = F[flat, c, i]
                    v[i] = x
                    rate = max(rate, abs(x) / h[i])
                if rate == 0.0:
                    step[row, c] = np.inf
                    for i in range(d):
                        delta[row, c, i] = 0.0
                    continue
                tau = cfl / rate
                if midpoint:
                    for i in range(d):
                        mid[i] = cur[i] + 0.5 * tau * v[i] / h[i]
                    _velocity_at(mid, shape, strides, periodic, mode, f0, G, controls[c], F, c, v, steps)
                    reach = 0.0
                    for i in range(d):
                        reach = max(reach, abs(tau * v[i] / h[i]))
                    if reach > 0.0:  # O(tau^2) change: still second order; lands on a grid line
                        tau *= cfl / reach
                step[row, c] = tau
                fastest = 0
                for i in range(d):  # the clip only removes rounding beyond cfl (tau |v_i| / h_i <= cfl)
                    delta[row, c, i] = min(max(tau * v[i] / h[i], -cfl), cfl)
                    if abs(delta[row, c, i]) > abs(delta[row, c, fastest]):
                        fastest = i
                # exactly cfl cells along the fastest dimension (not 1 - 1e-16): one corner layer, not two
                delta[row, c, fastest] = cfl if delta[row, c, fastest] > 0 else -cfl
