"""Landing steps and interpolation stencils of the semi-Lagrangian solver (numba).

:func:`build_landing` computes where each control carries a grid state in one
step (Euler or the explicit midpoint rule, with ``f`` sampled on the grid), as an
offset ``delta`` from the cell in index units. :func:`_cell_stencils` turns the
offsets into multilinear stencils with the cell's own weight split off, and
:func:`build_class_stencils` stores them once per stencil class (see
:mod:`ttr_plugins.solvers._sl_classes`). The fractional weights depend on
``delta`` alone (``floor(delta)`` and ``delta - floor(delta)``), never on the
cell's index, so every cell of a class gets bit-identical weights.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_plugins.solvers._lf_kernels import OBSTACLE


@numba.njit(cache=True)
def _cell_stencils(flat, cur, delta, step, shape, strides, periodic, status, check_obstacles, idx_out, w_out,
                   nnz_out, tau_out, lo_idx, hi_idx, frac):
    """Stencils of cell ``flat`` (index ``cur``, shape ``(d,)``) for every control, normalised.

    The cell's own interpolation weight ``w_s`` is solved exactly:
    ``phi = tau / (1 - w_s) + sum_{j != s} w_j / (1 - w_s) phi_j``.

    Args:
        delta: landing offsets in index units, shape ``(K, d)``.
        step: each control's time step, shape ``(K,)`` (inf: the control does not move).

    Writes, per control ``k``, the ``nnz_out[k]`` corners with nonzero weight other
    than the cell itself into ``idx_out[k, :nnz]`` (flat indices) and
    ``w_out[k, :nnz]`` (weights divided by ``1 - w_s``), each ``(K, 2^d)``, and
    ``tau_out[k] = tau_k / (1 - w_s)`` (inf where the control does not move or, with
    ``check_obstacles``, touches an obstacle). ``lo_idx``, ``hi_idx`` (int64) and
    ``frac`` (float64), each ``(d,)``, are scratch buffers (no allocation per cell).
    """
    d = shape.shape[0]
    for c in range(tau_out.shape[0]):
        tau_out[c] = np.inf
        nnz_out[c] = 0
        if step[c] == np.inf:
            continue
        for i in range(d):  # wrapped (periodic) or clamped onto the edge (outflow)
            m = shape[i]
            whole = np.floor(delta[c, i])
            part = delta[c, i] - whole
            j = cur[i] + int(whole)
            if periodic[i]:
                lo_idx[i] = j % m
                hi_idx[i] = (lo_idx[i] + 1) % m
                frac[i] = part
            elif j < 0:
                lo_idx[i], hi_idx[i], frac[i] = 0, 1, 0.0
            elif j == m - 1 and part == 0.0:  # exactly on the edge: the same corners as inside
                lo_idx[i], hi_idx[i], frac[i] = m - 1, m - 1, 0.0
            elif j >= m - 1:
                lo_idx[i], hi_idx[i], frac[i] = m - 2, m - 1, 1.0
            else:
                lo_idx[i], hi_idx[i], frac[i] = j, j + 1, part
        own = 0.0
        blocked = False
        count = 0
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
            if w == 0.0:
                continue
            if check_obstacles and status[idx] == OBSTACLE:
                blocked = True
            if idx == flat:
                own += w
            else:
                idx_out[c, count] = idx
                w_out[c, count] = w
                count += 1
        if blocked or own >= 1.0 - 1e-12:
            continue
        stay = 1.0 - own
        for j in range(count):
            w_out[c, j] /= stay
        nnz_out[c] = count
        tau_out[c] = step[c] / stay


@numba.njit(cache=True)
def unravel(flat, shape, out):
    """C-order index of ``flat`` into ``out`` (int64, shape ``(d,)``)."""
    rest = flat
    for i in range(shape.shape[0] - 1, -1, -1):
        out[i] = rest % shape[i]
        rest //= shape[i]


@numba.njit(cache=True, inline="always")
def class_of(cur, class_strides):
    """Class index of the cell at index ``cur``: ``sum_k cur_k class_strides_k`` (no temporary array)."""
    cls = 0
    for k in range(cur.shape[0]):
        cls += cur[k] * class_strides[k]
    return cls


@numba.njit(cache=True, parallel=True)
def build_class_stencils(rep_cells, shape, strides, periodic, delta, step, corner_off, corner_w, nnz, tau):
    """Stencils of each class's representative cell, as flat offsets from it.

    ``corner_off``/``corner_w`` ``(C, K, 2^d)``, ``nnz``/``tau`` ``(C, K)``, as
    written by :func:`_cell_stencils`. Obstacles are not checked here: cells
    near one take the per-visit path.
    """
    d = shape.shape[0]
    n_controls = step.shape[1]
    no_status = np.zeros(1, dtype=np.int8)
    for c in numba.prange(rep_cells.shape[0]):
        cur = np.empty(d, dtype=np.int64)
        lo_idx = np.empty(d, dtype=np.int64)
        hi_idx = np.empty(d, dtype=np.int64)
        frac = np.empty(d)
        idx = np.empty((n_controls, 1 << d), dtype=np.int64)
        flat = rep_cells[c]
        unravel(flat, shape, cur)
        _cell_stencils(flat, cur, delta[c], step[c], shape, strides, periodic, no_status, False, idx, corner_w[c],
                       nnz[c], tau[c], lo_idx, hi_idx, frac)
        for k in range(n_controls):
            for j in range(nnz[c, k]):
                corner_off[c, k, j] = idx[k, j] - flat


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
def build_landing(cells, shape, strides, periodic, h, mode, f0, G, controls, F, cfl, midpoint, delta, step):
    """Landing offsets ``delta`` ``(len(cells), K, d)`` (index units) and steps ``(len(cells), K)``.

    ``f(s, a)`` comes from grid samples: ``f0 + G a`` (mode 0) or ``F[:, k]``
    (mode 2). With ``midpoint``, the second stage evaluates ``f`` at the
    half-step point by multilinear interpolation of those samples (explicit
    midpoint rule, second order in the step); the step is then shortened where
    needed so that no offset exceeds ``cfl`` cells, which keeps every stencil
    inside the ``(2 ceil(cfl) + 1)^d`` block that locking watches.
    """
    d = shape.shape[0]
    n_controls = delta.shape[1]
    chunk = 256
    for block in numba.prange((cells.shape[0] + chunk - 1) // chunk):
        cur = np.empty(d, dtype=np.int64)
        v = np.empty(d)
        mid = np.empty(d)
        for row in range(block * chunk, min((block + 1) * chunk, cells.shape[0])):
            flat = cells[row]
            unravel(flat, shape, cur)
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
                    step[row, c] = np.inf
                    for i in range(d):
                        delta[row, c, i] = 0.0
                    continue
                tau = cfl / rate
                if midpoint:
                    for i in range(d):
                        mid[i] = cur[i] + 0.5 * tau * v[i] / h[i]
                    _velocity_at(mid, shape, strides, periodic, mode, f0, G, controls[c], F, c, v)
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


@numba.njit(cache=True, parallel=True)
def build_cell_stencils(cells, shape, strides, periodic, class_strides, status, delta, step, corner_idx, corner_w,
                        nnz, tau):
    """Stencils of individual ``cells`` (flat indices, ``(M,)``), from their classes' offsets.

    For the cells that cannot share their class stencil (near an edge of an
    invariant axis or an obstacle): flat corner indices ``corner_idx`` and
    ``corner_w`` ``(M, K, 2^d)``, ``nnz``/``tau`` ``(M, K)``, with edge clamping
    and the obstacle rule.
    """
    d = shape.shape[0]
    n_controls = step.shape[1]
    chunk = 256
    for block in numba.prange((cells.shape[0] + chunk - 1) // chunk):
        cur = np.empty(d, dtype=np.int64)
        lo_idx = np.empty(d, dtype=np.int64)
        hi_idx = np.empty(d, dtype=np.int64)
        frac = np.empty(d)
        idx = np.empty((n_controls, 1 << d), dtype=np.int64)
        for row in range(block * chunk, min((block + 1) * chunk, cells.shape[0])):
            flat = cells[row]
            unravel(flat, shape, cur)
            cls = class_of(cur, class_strides)
            _cell_stencils(flat, cur, delta[cls], step[cls], shape, strides, periodic, status, True, idx,
                           corner_w[row], nnz[row], tau[row], lo_idx, hi_idx, frac)
            for k in range(n_controls):
                for j in range(nnz[row, k]):
                    corner_idx[row, k, j] = idx[k, j]
