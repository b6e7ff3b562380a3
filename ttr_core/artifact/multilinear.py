"""Multilinear interpolation kernels unrolled for 2, 3 and 4 dimensions (compiled, numba).

The general kernel of :mod:`ttr_core.artifact.interpolate` builds the ``2**n`` corner weights in
scratch arrays, which costs memory traffic and loops whose trip count the compiler does
not know. Most TTR grids have 2 to 4 dimensions (a 6-D model is solved as 4-D subsystems),
so these kernels spell the cell out instead: one :func:`axis` call per dimension, the
``2**n`` corner values read at once, and a tree of linear interpolations along the last
axis first. ``benchmarks/wrapper_overhead.py`` measures them against the general kernel.

Each ``rangeN`` interpolates ``states[start:stop]`` into ``out`` and ``outside`` with the
general kernel's conventions: periodic axes wrap, other axes clamp (``outside`` True), and
a NaN (or an infinite or absurdly large periodic) coordinate gives ``(nan, True)``; such a state reads the
grid's first cell and discards the value. The loop bodies are written out, not calls of an
inlined per-state function taking the arrays: measured, that form runs at half the speed.
The 3- and 4-D loops take two passes over blocks of states (:func:`range3`); the 2-D loop,
whose grids are small and whose work is arithmetic, takes one.

Each dimension has its own serial and single-state kernel (:data:`KERNELS`), so a fresh
install compiles only the dimension it uses (the single-state kernel calls the compiled
range function). A large batch runs the serial kernel on slices in threads
(:mod:`ttr_core.threads`), not in a numba ``parallel=True`` kernel, which cost as much
compile time again and is not fork-safe. numba caches kernels on disk per file: after editing a module whose code
another module's kernel inlines, run ``make clean-jit``.
"""

from __future__ import annotations

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@numba.njit(cache=True, inline="always")
def axis(t, m, stride, periodic, wrap):  # noqa: ANN001, ANN201
    """The cell along one axis: ``(offset of the lower corner, fraction, offset to the upper
    neighbour, clamped)`` for coordinate ``t`` in index units (:func:`index_units`) on an axis
    of ``m`` points; ``wrap`` is ``1 / m``, computed once per call of the kernel."""
    clamped = False
    if periodic:
        t = t - np.floor(t * wrap) * m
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
def index_units(x, lower, inverse):  # noqa: ANN001, ANN201
    """Coordinate ``x`` in index units, ``(x - lower) / spacing``, as a product with ``inverse = 1 / spacing``
    (computed once per call of the kernel): a division per coordinate made the lookup 1.6x slower
    (``benchmarks/lookup_floor.py``). Every lookup path computes it so (the general kernel of
    :mod:`~ttr_core.artifact.interpolate` and the torch one too), so that they agree bit for bit on
    which states are outside."""
    return (x - lower) * inverse


PERIODIC_LIMIT = 2.0**40
"""The largest ``|x - lower| / spacing`` of a periodic coordinate that has a cell: beyond it the
wrap ``t - floor(t / m) m`` loses the cell (and at 1e308 it overflows to NaN), so such a
state is unreadable, like NaN, instead of being read at a garbage index."""


@numba.njit(cache=True, inline="always")
def unreadable(t, periodic):  # noqa: ANN001, ANN201
    """Whether coordinate ``t`` (index units) has no cell: NaN, or on a periodic axis infinite or
    so large (checked after scaling, where an overflow shows) that it exceeds
    :data:`PERIODIC_LIMIT`. Bitwise, not short-circuit, operators: one branch per state
    instead of several (twice as fast)."""
    return (t != t) | (periodic & ~(abs(t) < PERIODIC_LIMIT))


@numba.njit(cache=True, inline="always")
def inverses(spacing, shape, d):  # noqa: ANN001, ANN201
    """``(1 / spacing[d], 1 / shape[d])``: the per-call constants of :func:`index_units` and :func:`axis`."""
    return 1.0 / spacing[d], 1.0 / shape[d]


@numba.njit(cache=True, inline="always")
def lerp(a, b, f):  # noqa: ANN001, ANN201
    return a + f * (b - a)


@intrinsic
def prefetch(typingctx, array, index):  # noqa: ANN001, ANN201
    """``prefetch(array, i)``: ask the CPU to bring the cache line of ``array[i]`` (1-D) into the
    caches (LLVM's ``llvm.prefetch``, a hint: it never faults and changes no value)."""
    signature = types.void(array, index)

    def codegen(context, builder, sig, args):  # noqa: ANN001, ANN202
        array_type = sig.args[0]
        data = context.make_array(array_type)(context, builder, args[0])
        pointer = cgutils.get_item_pointer(context, builder, array_type, data, [args[1]], wraparound=False,
                                           boundscheck=False)
        byte_pointer = builder.bitcast(pointer, ir.IntType(8).as_pointer())
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [byte_pointer.type, i32, i32, i32]),
                                            "llvm.prefetch.p0i8")
        builder.call(fn, [byte_pointer, ir.Constant(i32, 0), ir.Constant(i32, 3), ir.Constant(i32, 1)])  # read, keep, data
        return context.get_dummy_value()

    return signature, codegen



@numba.njit(cache=True)
def range2(values, lower, spacing, shape, strides, periodic, states, out, outside, start, stop):  # noqa: ANN001, ANN201
    """Interpolate 2-D ``states[start:stop]`` into ``out`` and ``outside``."""
    (v0, w0), (v1, w1) = inverses(spacing, shape, 0), inverses(spacing, shape, 1)
    for k in range(start, stop):
        t0, t1 = index_units(states[k, 0], lower[0], v0), index_units(states[k, 1], lower[1], v1)
        bad = unreadable(t0, periodic[0]) | unreadable(t1, periodic[1])
        if bad:  # read the first cell instead; the result is NaN
            t0, t1 = 0.0, 0.0
        b0, f0, s0, c0 = axis(t0, shape[0], strides[0], periodic[0], w0)
        b1, f1, s1, c1 = axis(t1, shape[1], strides[1], periodic[1], w1)
        i = b0 + b1
        value = lerp(lerp(values[i], values[i + s1], f1), lerp(values[i + s0], values[i + s0 + s1], f1), f0)
        out[k] = np.nan if bad else value
        outside[k] = bad | c0 | c1


@numba.njit(cache=True, inline="always")
def _square(values, i, s1, s2, f1, f2):  # noqa: ANN001, ANN202
    """Bilinear value on the last two axes of the face with lower corner ``i``."""
    low = lerp(values[i], values[i + s2], f2)
    high = lerp(values[i + s1], values[i + s1 + s2], f2)
    return lerp(low, high, f1)


GATHER = 64
"""States per block of the two-phase loops of :func:`range3` and :func:`range4`."""


@numba.njit(cache=True)
def range3(values, lower, spacing, shape, strides, periodic, states, out, outside, start, stop):  # noqa: ANN001, ANN201
    """Interpolate 3-D ``states[start:stop]`` into ``out`` and ``outside``.

    In blocks of :data:`GATHER` states, two passes: each state's cell (corner index, steps,
    fractions) into scratch, with a :func:`prefetch` of its corners' cache lines, then the
    corner reads and the lerps. When these were written, the lookup of random states in a 5 MB
    grid measured memory-bound (an L1-resident grid ran 3.4x faster); the two passes alone gave
    a median 1.15x over the one-pass loop, the prefetches another 1.45x (5M random 3-D states;
    the same bits). On the machine of ``results/bench/lookup_floor.json``
    (``benchmarks/lookup_floor.py``) fresh random states cost about 1.1x cached ones in a 2.4 MB
    grid and 1.7x in an 88 MB one: mostly arithmetic at the sizes of the tasks' grids.
    """
    m = min(GATHER, stop - start)
    corner, step0, step1, step2 = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64)
    frac0, frac1, frac2 = np.empty(m), np.empty(m), np.empty(m)
    bad = np.empty(m, np.bool_)
    (v0, w0), (v1, w1), (v2, w2) = inverses(spacing, shape, 0), inverses(spacing, shape, 1), inverses(spacing, shape, 2)
    for begin in range(start, stop, GATHER):
        end = min(stop, begin + GATHER)
        for k in range(begin, end):
            j = k - begin
            t0, t1 = index_units(states[k, 0], lower[0], v0), index_units(states[k, 1], lower[1], v1)
            t2 = index_units(states[k, 2], lower[2], v2)
            b = unreadable(t0, periodic[0]) | unreadable(t1, periodic[1]) | unreadable(t2, periodic[2])
            if b:
                t0, t1, t2 = 0.0, 0.0, 0.0
            b0, frac0[j], s0, c0 = axis(t0, shape[0], strides[0], periodic[0], w0)
            b1, frac1[j], s1, c1 = axis(t1, shape[1], strides[1], periodic[1], w1)
            b2, frac2[j], step2[j], c2 = axis(t2, shape[2], strides[2], periodic[2], w2)
            i = b0 + b1 + b2
            corner[j], step0[j], step1[j] = i, s0, s1
            # the corners' cache lines (the last axis's neighbours usually share one), fetched while
            # the block's other cells are computed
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


@numba.njit(cache=True)
def range4(values, lower, spacing, shape, strides, periodic, states, out, outside, start, stop):  # noqa: ANN001, ANN201
    """Interpolate 4-D ``states[start:stop]`` into ``out`` and ``outside``, in two passes as :func:`range3`."""
    m = min(GATHER, stop - start)
    corner, step0, step1 = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m, np.int64)
    step2, step3 = np.empty(m, np.int64), np.empty(m, np.int64)
    frac0, frac1, frac2, frac3 = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    bad = np.empty(m, np.bool_)
    (v0, w0), (v1, w1), (v2, w2) = inverses(spacing, shape, 0), inverses(spacing, shape, 1), inverses(spacing, shape, 2)
    v3, w3 = inverses(spacing, shape, 3)
    for begin in range(start, stop, GATHER):
        end = min(stop, begin + GATHER)
        for k in range(begin, end):
            j = k - begin
            t0, t1 = index_units(states[k, 0], lower[0], v0), index_units(states[k, 1], lower[1], v1)
            t2, t3 = index_units(states[k, 2], lower[2], v2), index_units(states[k, 3], lower[3], v3)
            b = (unreadable(t0, periodic[0]) | unreadable(t1, periodic[1]) | unreadable(t2, periodic[2])
                 | unreadable(t3, periodic[3]))
            if b:
                t0, t1, t2, t3 = 0.0, 0.0, 0.0, 0.0
            b0, frac0[j], s0, c0 = axis(t0, shape[0], strides[0], periodic[0], w0)
            b1, frac1[j], s1, c1 = axis(t1, shape[1], strides[1], periodic[1], w1)
            b2, frac2[j], s2, c2 = axis(t2, shape[2], strides[2], periodic[2], w2)
            b3, frac3[j], step3[j], c3 = axis(t3, shape[3], strides[3], periodic[3], w3)
            i = b0 + b1 + b2 + b3
            corner[j], step0[j], step1[j], step2[j] = i, s0, s1, s2
            for o0 in (0, s0):  # as in range3: one line per corner pair along the last axis
                for o1 in (0, s1):
                    prefetch(values, i + o0 + o1)
                    prefetch(values, i + o0 + o1 + s2)
            bad[j] = b
            outside[k] = b | c0 | c1 | c2 | c3
        for k in range(begin, end):
            j = k - begin
            i, s1, s2, s3, f1, f2, f3 = corner[j], step1[j], step2[j], step3[j], frac1[j], frac2[j], frac3[j]
            h = i + step0[j]
            low = lerp(_square(values, i, s2, s3, f2, f3), _square(values, i + s1, s2, s3, f2, f3), f1)
            high = lerp(_square(values, h, s2, s3, f2, f3), _square(values, h + s1, s2, s3, f2, f3), f1)
            out[k] = np.nan if bad[j] else lerp(low, high, frac0[j])


ZERO = np.int64(0)
"""The first row of the serial and one-state kernels' calls: a typed int64 (a literal 0 would compile
each range function a second time, for ``Literal[int](0)``)."""


# One serial and one single-state kernel per dimension, each with its own name: a grid compiles
# only its own dimension's (the first call after a fresh install pays for one dimension, not for
# all), and numba's disk cache keeps them apart. The serial kernels release the GIL:
# ttr_core.threads runs them on slices of a large batch in threads.
@numba.njit(cache=True, nogil=True)
def serial2(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    range2(values, lower, spacing, shape, strides, periodic, states, out, outside, ZERO, np.int64(states.shape[0]))


@numba.njit(cache=True, nogil=True)
def serial3(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    range3(values, lower, spacing, shape, strides, periodic, states, out, outside, ZERO, np.int64(states.shape[0]))


@numba.njit(cache=True, nogil=True)
def serial4(values, lower, spacing, shape, strides, periodic, states, out, outside):  # noqa: ANN001, ANN201
    range4(values, lower, spacing, shape, strides, periodic, states, out, outside, ZERO, np.int64(states.shape[0]))


@numba.njit(cache=True, inline="always")
def unpack_layout(layout):  # noqa: ANN001, ANN201
    """``(lower, spacing, shape, strides, periodic)`` from a one-state layout ``(5, n)`` float64
    (:func:`one_state_layout`): the single-state kernels take three arguments instead of seven,
    which makes each call about 1.5 us cheaper in a training loop (numba types every argument)."""
    n = layout.shape[1]
    shape, strides, periodic = np.empty(n, np.int64), np.empty(n, np.int64), np.empty(n, np.bool_)
    for d in range(n):
        shape[d], strides[d], periodic[d] = int(layout[2, d]), int(layout[3, d]), layout[4, d] != 0.0
    return layout[0], layout[1], shape, strides, periodic


def one_state_layout(lower: np.ndarray, spacing: np.ndarray, shape: np.ndarray, strides: np.ndarray,
                     periodic: np.ndarray) -> np.ndarray:
    """The grid arrays stacked as one float64 array ``(5, n)`` for the single-state kernels
    (sizes and strides are integers below 2**53, so float64 holds them exactly)."""
    return np.ascontiguousarray(np.stack([lower, spacing, shape, strides, periodic]).astype(np.float64))


@numba.njit(cache=True)
def one2(values, layout, state):  # noqa: ANN001, ANN201
    """``(phi, outside)`` of one 2-D state ``(2,)``; ``layout`` from :func:`one_state_layout`."""
    out, outside = np.empty(1), np.empty(1, dtype=np.bool_)
    range2(values, *unpack_layout(layout), state.reshape((1, 2)), out, outside, ZERO, np.int64(1))
    return out[0], outside[0]


@numba.njit(cache=True)
def one3(values, layout, state):  # noqa: ANN001, ANN201
    """``(phi, outside)`` of one 3-D state ``(3,)``; ``layout`` from :func:`one_state_layout`."""
    out, outside = np.empty(1), np.empty(1, dtype=np.bool_)
    range3(values, *unpack_layout(layout), state.reshape((1, 3)), out, outside, ZERO, np.int64(1))
    return out[0], outside[0]


@numba.njit(cache=True)
def one4(values, layout, state):  # noqa: ANN001, ANN201
    """``(phi, outside)`` of one 4-D state ``(4,)``; ``layout`` from :func:`one_state_layout`."""
    out, outside = np.empty(1), np.empty(1, dtype=np.bool_)
    range4(values, *unpack_layout(layout), state.reshape((1, 4)), out, outside, ZERO, np.int64(1))
    return out[0], outside[0]


#: ``ndim -> (serial kernel, one-state kernel)``; :mod:`ttr_core.threads` runs a large batch's slices in threads.
KERNELS = {2: (serial2, one2), 3: (serial3, one3), 4: (serial4, one4)}
