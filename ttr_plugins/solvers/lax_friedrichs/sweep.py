"""Compiled Gauss-Seidel Lax-Friedrichs sweeps for the stationary TTR equation.

One call of :func:`sweep` visits every cell once in one of the ``2^d``
orderings (each dimension ascending or descending) and applies the update of
Kao, Osher and Qian (2004) in the form of Zhang, Zhao and Qian (2006)::

    phi_new = phi + ( -H(s, (p+ + p-)/2) + sum_k alpha_k (p_k+ - p_k-)/2 ) / sum_k alpha_k/h_k

with ``H(s, p) = max_a {-p . f(s, a)} - 1`` (Eq. (HJPDE) of the paper). For first
order, ``p+-`` are one-sided differences and ``phi = min(phi, phi_new)``; for
second order they are WENO3 reconstructions and the update is not clipped,
except at cells with a one-sided stencil (grid edge, obstacle), which keep the
monotone ``min`` update: the extrapolated difference can otherwise amplify.

Boundary and obstacle cells: a neighbour that lies outside a non-periodic grid
edge is replaced by linear extrapolation from the other side (``p+ = p-`` or
``p- = p+``), so characteristics leave through the grid edge (outflow). A
neighbour inside an obstacle is replaced the same way, with a state constraint
on top: the one-sided slope is clipped so that the optimal motion never points
into the obstacle (with the obstacle on the minus side, ``p = min(p+, 0)``).
Without the clip the extrapolated slope lets the obstacle's face act as an
inflow boundary, and values behind a wall came out about 25 % low. A one-sided
slope towards a still unreached cell (phi >= BIG/2) counts as 0. Cells are
locked (skipped) until a neighbour in their stencil changes, which makes later
sweeps cheap.

Hamiltonian modes: 0 = control-affine with box controls, 1 = control-affine
with a Euclidean-ball control set, 2 = a sampled control set.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_core.problem.cells import BIG, FREE, GOAL, OBSTACLE  # noqa: F401 (the kernels read them as constants)


@numba.njit(cache=True, inline="always")
def _min_p_dot_f(cell, p, mode, f0, G, uc, ur, F):
    d = p.shape[0]
    if mode == 2:
        best = np.inf
        for k in range(F.shape[1]):
            acc = 0.0
            for i in range(d):
                acc += p[i] * F[cell, k, i]
            if acc < best:
                best = acc
        return best
    acc = 0.0
    for i in range(d):
        acc += p[i] * f0[cell, i]
    m = G.shape[2]
    norm2 = 0.0
    for j in range(m):
        s = 0.0
        for i in range(d):
            s += p[i] * G[cell, i, j]
        if mode == 0:
            acc += s * uc[j] - abs(s) * ur[j]
        else:
            acc += s * uc[j]
            norm2 += s * s
    if mode == 1:
        acc -= ur[0] * np.sqrt(norm2)
    return acc


@numba.njit(cache=True, inline="always")
def _neighbour(flat, i, m, stride, periodic, offset):
    """Flat index of the cell ``offset`` steps along one dimension, or -1 off-grid."""
    j = i + offset
    if periodic:
        j = j % m
    elif j < 0 or j >= m:
        return -1
    return flat + (j - i) * stride


@numba.njit(cache=True)
def sweep(phi, status, active, shape, strides, periodic, h, alpha, mode, f0, G, uc, ur, F, ascending, order, lock_tol):
    """One Gauss-Seidel sweep in the ordering ``ascending``; returns the max change."""
    d = shape.shape[0]
    n_cells = phi.shape[0]
    counter = np.zeros(d, dtype=np.int64)
    cur = np.zeros(d, dtype=np.int64)
    p = np.empty(d)
    max_change = 0.0
    eps = 1e-6
    half_big = BIG / 2
    for _ in range(n_cells):
        flat = 0
        for k in range(d):
            i = counter[k] if ascending[k] else shape[k] - 1 - counter[k]
            cur[k] = i
            flat += i * strides[k]
        # advance the odometer (last dimension fastest)
        k = d - 1
        while k >= 0:
            counter[k] += 1
            if counter[k] < shape[k]:
                break
            counter[k] = 0
            k -= 1
        if status[flat] != FREE or not active[flat]:
            continue
        active[flat] = False
        phi0 = phi[flat]
        denom = 0.0
        diss = 0.0
        one_sided = False
        for k in range(d):
            i, m, s = cur[k], shape[k], strides[k]
            jm = _neighbour(flat, i, m, s, periodic[k], -1)
            jp = _neighbour(flat, i, m, s, periodic[k], 1)
            wall_m = jm >= 0 and status[jm] == OBSTACLE
            wall_p = jp >= 0 and status[jp] == OBSTACLE
            if wall_m:
                jm = -1
            if wall_p:
                jp = -1
            pm = (phi0 - phi[jm]) / h[k] if jm >= 0 else 0.0
            pp = (phi[jp] - phi0) / h[k] if jp >= 0 else 0.0
            if order == 2 and jm >= 0 and jp >= 0 and phi[jm] < half_big and phi[jp] < half_big and phi0 < half_big:
                jmm = _neighbour(flat, i, m, s, periodic[k], -2)
                jpp = _neighbour(flat, i, m, s, periodic[k], 2)
                central = (phi[jp] - phi[jm]) / (2 * h[k])
                d2c = phi[jp] - 2 * phi0 + phi[jm]
                if jmm >= 0 and status[jmm] != OBSTACLE and phi[jmm] < half_big:
                    d2m = phi0 - 2 * phi[jm] + phi[jmm]
                    r = (eps + d2m * d2m) / (eps + d2c * d2c)
                    w = 1.0 / (1.0 + 2.0 * r * r)
                    pm = (1 - w) * central + w * (3 * phi0 - 4 * phi[jm] + phi[jmm]) / (2 * h[k])
                if jpp >= 0 and status[jpp] != OBSTACLE and phi[jpp] < half_big:
                    d2p = phi0 - 2 * phi[jp] + phi[jpp]
                    r = (eps + d2p * d2p) / (eps + d2c * d2c)
                    w = 1.0 / (1.0 + 2.0 * r * r)
                    pp = (1 - w) * central + w * (-3 * phi0 + 4 * phi[jp] - phi[jpp]) / (2 * h[k])
            if jm < 0 or jp < 0:
                one_sided = True
            if jm < 0 and jp < 0:
                pm = pp = 0.0
            elif jm < 0:  # extrapolate, unless the one neighbour left is unreached (a BIG-sized slope)
                pm = pp = pp if phi[jp] < half_big else 0.0
                if wall_m:  # state constraint: no optimal motion into the obstacle (-k) side
                    pm = pp = min(pp, 0.0)
            elif jp < 0:
                pp = pm = pm if phi[jm] < half_big else 0.0
                if wall_p:
                    pp = pm = max(pm, 0.0)
            p[k] = 0.5 * (pp + pm)
            a = alpha[flat, k]
            diss += 0.5 * a * (pp - pm)
            denom += a / h[k]
        if denom <= 0.0:
            continue
        hamiltonian = -_min_p_dot_f(flat, p, mode, f0, G, uc, ur, F) - 1.0
        new = phi0 + (diss - hamiltonian) / denom
        if order == 1 or one_sided:  # one-sided cells stay monotone (see module docstring)
            new = min(new, phi0)
        if new < 0.0:
            new = 0.0
        change = abs(new - phi0)
        if change > max_change:
            max_change = change
        phi[flat] = new
        if change > lock_tol:
            active[flat] = True
            radius = 2 if order == 2 else 1
            for k in range(d):
                i, m, s = cur[k], shape[k], strides[k]
                for off in range(1, radius + 1):
                    for sign in (-1, 1):
                        j = _neighbour(flat, i, m, s, periodic[k], sign * off)
                        if j >= 0 and status[j] == FREE:
                            active[j] = True
    return max_change
