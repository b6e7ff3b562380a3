"""Landing points and interpolation stencils of the semi-Lagrangian solver (numba).

:func:`build_landing` computes where each control carries each grid state in one
step (Euler or the explicit midpoint rule, with ``f`` sampled on the grid), and
:func:`build_stencils` turns landing points into multilinear stencils with the
cell's own weight split off. :mod:`ttr_plugins.solvers._sl_kernels` sweeps with them.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_plugins.solvers._lf_kernels import FREE, OBSTACLE


@numba.njit(cache=True)
def _cell_stencils(flat, landing, step, shape, strides, periodic, status, idx_out, w_out, tau_out, stay_out,
                   lo_idx, hi_idx, frac):
    """Stencils of cell ``flat`` for every control from its landing points.

    Args:
        landing: landing points in index units, shape ``(K, d)``.
        step: each control's time step, shape ``(K,)`` (inf: the control does not move).

    Writes ``idx_out``/``w_out`` of shape ``(K, 2^d)`` (own corner weight 0),
    ``tau_out`` (inf where the control does not move or touches an obstacle) and
    ``stay_out = 1 - own weight``, each ``(K,)``. ``lo_idx``, ``hi_idx`` (int64) and
    ``frac`` (float64), each ``(d,)``, are scratch buffers (no allocation per cell).
    """
    d = shape.shape[0]
    for c in range(tau_out.shape[0]):
        tau_out[c] = np.inf
        stay_out[c] = 1.0
        if step[c] == np.inf:
            continue
        for i in range(d):  # wrapped (periodic) or clamped onto the edge (outflow)
            m = shape[i]
            t = landing[c, i]
            if periodic[i]:
                t = t % m
                i0 = min(int(np.floor(t)), m - 1)
                hi_idx[i] = (i0 + 1) % m
            else:
                t = min(max(t, 0.0), m - 1.0)
                i0 = min(int(np.floor(t)), m - 2)
                hi_idx[i] = i0 + 1
            lo_idx[i] = i0
            frac[i] = t - i0
        own = 0.0
        blocked = False
        for corner in range(1 << d):
            idx = 0
            w = 1.0
            for i in range(d):
                if (corner >> i) & 1:
                    idx += hi_idx[i] * strides[i]
                    w *= frac[i]
                else:
                    idx += lo_idx[i] * strides[i]
                    w *= 1.0 - frac[i]
            if w != 0.0 and status[idx] == OBSTACLE:
                blocked = True
            if idx == flat:
                own += w
                w = 0.0
            idx_out[c, corner] = idx
            w_out[c, corner] = w
        if not blocked and own < 1.0 - 1e-12:
            tau_out[c] = step[c]
            stay_out[c] = 1.0 - own


@numba.njit(cache=True, parallel=True)
def build_stencils(status, shape, strides, periodic, landing, step, corner_idx, corner_w, tau, stay):
    """Precompute every free cell's stencils: ``corner_idx``/``corner_w`` ``(N, K, 2^d)``, ``tau``/``stay`` ``(N, K)``."""
    n_cells = status.shape[0]
    chunk = 4096
    d = shape.shape[0]
    for block in numba.prange((n_cells + chunk - 1) // chunk):
        lo_idx = np.empty(d, dtype=np.int64)
        hi_idx = np.empty(d, dtype=np.int64)
        frac = np.empty(d)
        for flat in range(block * chunk, min((block + 1) * chunk, n_cells)):
            if status[flat] == FREE:
                _cell_stencils(flat, landing[flat], step[flat], shape, strides, periodic, status,
                               corner_idx[flat], corner_w[flat], tau[flat], stay[flat], lo_idx, hi_idx, frac)


@numba.njit(cache=True, inline="always")
def _velocity_at(point, shape, strides, periodic, mode, f0, G, control, F, c, out):
    """Multilinear interpolation of ``f(., a_c)`` at ``point`` (index units) into ``out``, shape ``(d,)``."""
    d = shape.shape[0]
    for i in range(d):
        out[i] = 0.0
    for corner in range(1 << d):
        idx = 0
        w = 1.0
        for i in range(d):
            m = shape[i]
            t = point[i]
            if periodic[i]:
                t = t % m
                i0 = min(int(np.floor(t)), m - 1)
                i1 = (i0 + 1) % m
            else:
                t = min(max(t, 0.0), m - 1.0)
                i0 = min(int(np.floor(t)), m - 2)
                i1 = i0 + 1
            fr = t - i0
            if (corner >> i) & 1:
                idx += i1 * strides[i]
                w *= fr
            else:
                idx += i0 * strides[i]
                w *= 1.0 - fr
        if w == 0.0:
            continue
        for i in range(d):
            if mode == 0:
                v = f0[idx, i]
                for j in range(control.shape[0]):
                    v += G[idx, i, j] * control[j]
            else:
                v = F[idx, c, i]
            out[i] += w * v


@numba.njit(cache=True, parallel=True)
def build_landing(shape, strides, periodic, h, mode, f0, G, controls, F, cfl, midpoint, landing, step):
    """Landing points ``(N, K, d)`` (index units) and steps ``(N, K)`` of every cell and control.

    ``f(s, a)`` comes from grid samples: ``f0 + G a`` (mode 0) or ``F[:, k]``
    (mode 2). With ``midpoint``, the second stage evaluates ``f`` at the
    half-step point by multilinear interpolation of those samples (explicit
    midpoint rule, second order in the step).
    """
    d = shape.shape[0]
    n_cells = landing.shape[0]
    n_controls = landing.shape[1]
    chunk = 4096
    for block in numba.prange((n_cells + chunk - 1) // chunk):
        cur = np.empty(d)
        v = np.empty(d)
        mid = np.empty(d)
        for flat in range(block * chunk, min((block + 1) * chunk, n_cells)):
            rest = flat
            for i in range(d - 1, -1, -1):
                cur[i] = rest % shape[i]
                rest //= shape[i]
            for c in range(n_controls):
                rate = 0.0
                for i in range(d):
                    if mode == 0:
                        x = f0[flat, i]
                        for j in range(controls.shape[1]):
                            x += G[flat, i, j] * controls[c, j]
                    else:
                        x = F[flat, c, i]
                    v[i] = x
                    rate = max(rate, abs(x) / h[i])
                if rate == 0.0:
                    step[flat, c] = np.inf
                    for i in range(d):
                        landing[flat, c, i] = cur[i]
                    continue
                tau = cfl / rate
                step[flat, c] = tau
                if midpoint:
                    for i in range(d):
                        mid[i] = cur[i] + 0.5 * tau * v[i] / h[i]
                    _velocity_at(mid, shape, strides, periodic, mode, f0, G, controls[c], F, c, v)
                for i in range(d):
                    landing[flat, c, i] = cur[i] + tau * v[i] / h[i]
