"""The 3-D lookup as it was before 2026-12-25, a division per coordinate: the baseline of ``lookup_floor.py``.

:func:`ttr_core.artifact.multilinear.range3` turns a coordinate into index units with a product by
``1 / spacing``, computed once per call (:func:`~ttr_core.artifact.multilinear.index_units`), and wraps a
periodic axis with a product by ``1 / m``. This is the same two-pass kernel with the divisions it had:
``(x - lower) / spacing`` per coordinate and ``t / m`` per periodic one. Kept here, not in the
package, only so that a benchmark can time both in the same run.
"""

from __future__ import annotations

import numba
import numpy as np

from ttr_core.artifact.multilinear import GATHER, PERIODIC_LIMIT, _square, lerp, prefetch


@numba.njit(cache=True, inline="always")
def _axis(x, lower, spacing, m, stride, periodic):  # noqa: ANN001, ANN202
    t = (x - lower) / spacing
    clamped = False
    if periodic:
        t = t - np.floor(t / m) * m
        i0 = int(t)
        if i0 >= m:
            i0 = m - 1
        step = stride if i0 + 1 < m else -(m - 1) * stride
    else:
        if t < 0.0:
            t, clamped = 0.0, True
        elif t > m - 1:
            t, clamped = float(m - 1), True
        i0 = int(t)
        if i0 > m - 2:
            i0 = m - 2
        step = stride
    return i0 * stride, t - i0, step, clamped


@numba.njit(cache=True, inline="always")
def _unreadable(x, periodic, lower, spacing):  # noqa: ANN001, ANN202
    return (x != x) | (periodic & ~(abs((x - lower) / spacing) < PERIODIC_LIMIT))


@numba.njit(cache=True, nogil=True)
def divided3(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    """:func:`~ttr_core.artifact.multilinear.serial3` with a division per coordinate (same arguments)."""
    stop = states.shape[0]
    m = min(GATHER, stop)
    corner, step0, step1, step2 = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64)
    frac0, frac1, frac2 = np.empty(m), np.empty(m), np.empty(m)
    bad = np.empty(m, np.bool_)
    for begin in range(0, stop, GATHER):
        end = min(stop, begin + GATHER)
        for k in range(begin, end):
            j = k - begin
            x0, x1, x2 = states[k, 0], states[k, 1], states[k, 2]
            b = (_unreadable(x0, periodic[0], lower[0], spacing[0]) | _unreadable(x1, periodic[1], lower[1], spacing[1])
                 | _unreadable(x2, periodic[2], lower[2], spacing[2]))
            if b:
                x0, x1, x2 = lower[0], lower[1], lower[2]
            b0, frac0[j], s0, c0 = _axis(x0, lower[0], spacing[0], shape[0], strides[0], periodic[0])
            b1, frac1[j], s1, c1 = _axis(x1, lower[1], spacing[1], shape[1], strides[1], periodic[1])
            b2, frac2[j], step2[j], c2 = _axis(x2, lower[2], spacing[2], shape[2], strides[2], periodic[2])
            i = b0 + b1 + b2
            corner[j], step0[j], step1[j] = i, s0, s1
            prefetch(values, i)
            prefetch(values, i + s1)
            prefetch(values, i + s0)
            prefetch(values, i + s0 + s1)
            bad[j] = b
            outside[k] = b | c0 | c1 | c2
        for k in range(begin, end):
            j = k - begin
            i, s1, s2, f1, f2 = corner[j], step1[j], step2[j], frac1[j], frac2[j]
            value = lerp(_square(values, i, s1, s2, f1, f2), _square(values, i + step0[j], s1, s2, f1, f2), frac0[j])
            out[k] = np.nan if bad[j] else value
