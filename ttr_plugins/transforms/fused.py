"""The batched TTR reward of a vectorized env in compiled code: one call per step, lookup included.

A vector env of ``N`` envs steps; its states, flags and rewards are arrays in memory (numpy,
or CPU torch tensors viewed as numpy). :func:`vec_step` reads them and, for each env,

1. takes the state that ended the step: the observation's row, or, where the episode ended
   and the env gave one, the row of the final observation (those rows gathered and looked up
   in one call: a call per ended env paid for the lookup's scratch arrays each time);
2. derives the flags: termination is ``done and not time_out``; the goal flag is cleared by
   a collision;
3. runs the transform's formula (:mod:`ttr_plugins.transforms.step`, the same code as the
   one-step and array paths), with the distance of :func:`~ttr_plugins.transforms.rewards.distance_row`
   for the distance transforms;
4. writes the reward and, where the caller asks, the step's parts; adds the reward, the env's
   reward and the parts to the episode sums (a reset step of a ``NEXT_STEP`` env, a row of
   ``skip``, gets the env's reward and adds nothing);
5. stores the previous state, phi and validity for the next step (the reset row where an
   episode ended).

phi of the observation rows and of the final states comes from the unrolled lookup kernels of
:mod:`ttr_core.artifact.multilinear` (those of the one-env wrapper's lookup: the same bits), run by the same compiled call (one call per step: each
call of a compiled function costs a few microseconds of argument checks). A state whose phi
is NaN stops the kernel before it writes any state (it returns -1), so the caller can take
the general path, with its NaN policy, for that step.

:class:`FusedVecReward` serves a built-in transform (a :class:`~ttr_plugins.transforms.step.FormulaTransform`)
on a plain :class:`~ttr_core.artifact.ttr.TTRFunction` of 2 to 4 dimensions; :func:`fused_reward` returns
None for anything else, and the caller keeps its array path. Its callers: rsl-rl's
(:mod:`ttr_adapters.rsl_rl_fused`, on tensors) and the numpy vector wrappers'
(:mod:`ttr_adapters.fused_arrays`: SB3's ``VecTTRReward`` and gymnasium's ``TTRRewardVector``).
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from ttr_core.artifact.interpolate import grid_arrays
from ttr_core.artifact.multilinear import KERNELS, range2, range3, range4
from ttr_core.jit import compile_notice
from ttr_plugins.transforms.rewards import (
    DISTANCE,
    DISTANCE_POTENTIAL,
    DISTANCE_PROGRESS,
    ENV,
    POTENTIAL,
    PROGRESS,
    SPARSE,
    TTR,
    distance_row,
    distance_step,
    env_step,
    sparse_step,
    ttr_step,
)
from ttr_plugins.transforms.shaping import (
    distance_potential_step,
    distance_progress_step,
    potential_step,
    progress_step,
)
from ttr_plugins.transforms.step import FormulaTransform, Step

#: flag sources of :func:`vec_step`: an array of the env's, the termination flag, or never
FLAG_ARRAY, FLAG_TERMINATED, FLAG_NONE = 0, 1, 2


@numba.njit(inline="always")
def _formula(kind, p, x):  # noqa: ANN001, ANN202
    """``(reward, part 0, part 1, part 2)`` of step ``x`` for transform ``kind`` with numbers ``p``."""
    if kind == SPARSE:
        r, a = sparse_step(x, p[0], p[1])
        return r, a, 0.0, 0.0
    if kind == ENV:
        r, a = env_step(x)
        return r, a, 0.0, 0.0
    if kind == TTR:
        r, a, b = ttr_step(x, p[0], p[1], p[2], p[3], p[4])
        return r, a, b, 0.0
    if kind == DISTANCE:
        r, a, b = distance_step(x, p[0], p[1], p[2])
        return r, a, b, 0.0
    if kind == POTENTIAL:
        return potential_step(x, p[0], p[1], p[2], p[3])
    if kind == DISTANCE_POTENTIAL:
        return distance_potential_step(x, p[0], p[1], p[2])
    if kind == PROGRESS:
        return progress_step(x, p[0], p[1], p[2], p[3], p[4])
    return distance_progress_step(x, p[0], p[1], p[2])


@numba.njit(inline="always")
def _row(kind, p, phi, previous, valid, reached, hit, terminated, outside, env_reward, dist, prev_dist, gamma):  # noqa: ANN001, ANN202
    """``(reward, part 0, part 1, part 2)`` of one env's step, inlined into :func:`vec_step`'s loop. It was a
    compiled function of its own, called per env, so that the formulas would compile once whatever the caller's
    arrays; measured on 2026-12-25, the call cost 4 us a step at 1,024 envs (a tenth of the kernel), and inlined
    the kernel compiled faster too (3.6 s against 4.5 s for its first signature, 2.4 s against 3.1 s for a second)."""
    return _formula(kind, p, Step(phi, previous, valid, reached, hit, terminated, outside, env_reward, dist, prev_dist,
                                  gamma))


@numba.njit(cache=True)
def _lookup_rows(values, lower, spacing, shape, strides, periodic, states, phi, outside, start, stop):  # noqa: ANN001, ANN202
    """phi and the outside flags of rows ``start:stop`` of ``states`` ``(N, n)``, ``n`` of 2 to 4 (the unrolled
    kernels, which the one-env wrapper's lookup runs too: the same bits)."""
    ndim = states.shape[1]
    if ndim == 3:
        range3(values, lower, spacing, shape, strides, periodic, states, phi, outside, start, stop)
    elif ndim == 2:
        range2(values, lower, spacing, shape, strides, periodic, states, phi, outside, start, stop)
    else:
        range4(values, lower, spacing, shape, strides, periodic, states, phi, outside, start, stop)


@numba.njit(inline="always")
def _part(row, a, b, c, phi):  # noqa: ANN001, ANN202
    """Row ``row`` of an episode sum: part ``row < 3`` of the step, or phi (3)."""
    if row == 0:
        return a
    if row == 1:
        return b
    return c if row == 2 else phi


@numba.njit(cache=True, nogil=True)
def vec_step(kind, p, terms, grid, values, states, final_states, use_final, done, time_outs, goal_mode, goal,
             collision_mode, collided, env_reward, gamma, prev_phi, prev_valid, prev_states, reset_known, out, sums,
             sum_rows, counts, skip, step_parts):  # noqa: ANN001, ANN201
    """One step of ``N`` envs (module docstring), lookup included; returns the number of envs whose episode
    ended, or -1.

    Args:
        kind, p: the transform's code and numbers (:class:`FormulaTransform`).
        terms: ``(dims, target, weights, angles)`` of the distance (empty for TTR transforms).
        grid: ``(lower, spacing, shape, strides, periodic)`` of the TTR grid; ``values`` flat.
        states: the observation's state rows ``(N, n)``; ``final_states`` ``(N, n)`` the final
            observation's, read where ``use_final`` and ``done``.
        done, time_outs: ``(N,)`` flags of the env's step.
        goal_mode, goal, collision_mode, collided: each flag's source (``FLAG_*``) and array ``(N,)``.
        env_reward: the env's reward ``(N,)``; ``gamma`` the discount.
        prev_phi, prev_valid, prev_states: the previous step's, updated in place.
        reset_known: True when ``states`` holds the reset state of an env whose episode ended.
        out: ``(2 + T, N)``: the reward, phi (the transform's ``ttr`` part where it has one),
            and in the first columns the episode sums of the envs whose episode ended (in env
            order; their sums are then reset to 0).
        sums, sum_rows: episode sums ``(T, N)``, added to: the reward, the env's reward, then
            per row ``sum_rows[k]`` (``(T - 2,)``): part ``k < 3``, or phi (3).
        counts: out, ``(1,)`` int64: how many rows of ``states`` lie outside the grid (for
            the caller's :class:`~ttr_adapters.grid_watch.GridWatch`).
        skip: ``(N,)`` flags of the envs whose step only reset them (a ``NEXT_STEP`` vector env):
            their reward is the env's, their parts 0, and their episode sums do not change.
        step_parts: out, ``(P, N)``: the step's parts ``0..P-1`` (0 where ``skip``); ``P = 0``
            writes none.
    """
    n, ndim = states.shape
    lower, spacing, shape, strides, periodic = grid
    dims, target, weights, angles = terms
    uses_distance = kind == DISTANCE or kind == DISTANCE_POTENTIAL or kind == DISTANCE_PROGRESS
    phi_obs, outside_obs, outside = np.empty(n), np.empty(n, np.bool_), np.empty(n, np.bool_)
    # the states as float64 rows of their own: the lookups and distances then compile once, whatever the
    # dtype and layout of the caller's arrays (each of their signatures costs seconds of compile time)
    rows, finals, previous_row = np.empty((n, ndim)), np.empty((n, ndim)), np.empty(ndim)
    for i in range(n):
        for d in range(ndim):
            rows[i, d] = states[i, d]
    _lookup_rows(values, lower, spacing, shape, strides, periodic, rows, phi_obs, outside_obs, 0, n)
    phi_final = np.empty(n)
    if use_final:  # the final states of the envs that ended, gathered and looked up in one call
        ended_rows, n_final = np.empty(n, np.int64), 0
        for i in range(n):
            if done[i]:
                for d in range(ndim):
                    finals[n_final, d] = final_states[i, d]
                ended_rows[n_final] = i
                n_final += 1
        _lookup_rows(values, lower, spacing, shape, strides, periodic, finals, phi_final, outside, 0, n_final)
        for j in range(n_final - 1, -1, -1):  # then to each env's own row: row j <= env i, so backwards
            i = ended_rows[j]
            phi_final[i], outside[i] = phi_final[j], outside[j]
            for d in range(ndim):
                finals[i, d] = finals[j, d]
    beyond = 0
    for i in range(n):  # pass 1: phi after the step; stop before writing any state at a NaN
        beyond += outside_obs[i]
        if use_final and done[i]:
            value = phi_final[i]
        else:
            value, outside[i] = phi_obs[i], outside_obs[i]
        if value != value or phi_obs[i] != phi_obs[i]:
            return -1
        out[1, i] = value
    counts[0] = beyond
    ended = 0
    n_sums, n_parts = sums.shape[0], step_parts.shape[0]
    for i in range(n):  # pass 2: the reward, the episode sums, the next step's previous values
        ended_here = bool(done[i])
        terminated = ended_here and not time_outs[i]
        hit = (bool(collided[i]) if collision_mode == FLAG_ARRAY else
               (terminated if collision_mode == FLAG_TERMINATED else False))  # fmt: skip
        reached = bool(goal[i]) if goal_mode == FLAG_ARRAY else (terminated if goal_mode == FLAG_TERMINATED else False)
        reached = reached and not hit
        dist = prev_dist = 0.0
        if uses_distance:  # (no array variable in this loop: each assignment costs two atomic refcounts)
            if use_final and ended_here:
                dist = distance_row(finals[i], dims, target, weights, angles)
            else:
                dist = distance_row(rows[i], dims, target, weights, angles)
            prev_dist = dist
            if prev_valid[i]:
                for d in range(ndim):
                    previous_row[d] = prev_states[i, d]
                prev_dist = distance_row(previous_row, dims, target, weights, angles)
        phi = float(out[1, i])
        previous = float(prev_phi[i]) if prev_valid[i] else phi
        r, a, b, c = _row(kind, p, phi, previous, bool(prev_valid[i]), reached, hit, terminated, bool(outside[i]),
                          float(env_reward[i]), dist, prev_dist, float(gamma))
        if kind == TTR or kind == POTENTIAL or kind == PROGRESS:
            out[1, i] = a  # the transform's own phi part (capped), as the general path reports it
        if skip[i]:  # a reset step belongs to no episode
            out[0, i] = env_reward[i]
            for k in range(n_parts):
                step_parts[k, i] = 0.0
        else:
            out[0, i] = r
            for k in range(n_parts):
                step_parts[k, i] = _part(k, a, b, c, phi)
            sums[0, i] += r
            sums[1, i] += env_reward[i]
            for k in range(n_sums - 2):
                sums[2 + k, i] += _part(sum_rows[k], a, b, c, phi)
        if ended_here:
            for k in range(n_sums):
                out[2 + k, ended] = sums[k, i]
                sums[k, i] = 0.0
            ended += 1
        if ended_here and not reset_known:
            prev_valid[i] = False
            continue
        prev_phi[i] = phi_obs[i] if ended_here else phi
        for d in range(ndim):
            prev_states[i, d] = states[i, d]
        prev_valid[i] = True
    return ended


class FusedVecReward:
    """:func:`vec_step` bound to one transform and one TTR: the compiled reward of a vector env.

    Args:
        transform: a built-in transform.
        ttr: a :class:`~ttr_core.artifact.ttr.TTRFunction` of 2 to 4 dimensions, clamped outside its grid.

    Attributes:
        parts: the transform's part names, the rows of ``out_parts``.
        sum_names: the rows of the episode sums: ``shaped``, ``original``, the parts but
            ``reward_original``, and ``ttr`` where it is not a part.
    """

    def __init__(self, transform: FormulaTransform, ttr: Any) -> None:
        self.transform, self.ttr = transform, ttr
        self.kind = np.int64(transform.kind)
        self.numbers = np.zeros(6)
        self.numbers[: len(transform._numbers)] = transform._numbers
        self.terms = (transform.terms if transform.uses_distance else
                      (np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, np.bool_)))  # fmt: skip
        grid = ttr.grid
        self._lookup = KERNELS[grid.ndim][0]
        self._flat = np.ascontiguousarray(ttr._capped, dtype=np.float64).reshape(-1)
        self._grid = grid_arrays(grid)
        self.parts = transform.parts
        logged = [*transform.parts[:-1], *(("ttr",) if "ttr" not in transform.parts else ())]
        self.sum_names = ("shaped", "original", *logged)
        self.sum_rows = np.asarray([self.parts.index(name) if name in self.parts else 3 for name in logged], np.int64)
        self.counts = np.zeros(1, np.int64)  # the kernel's count of states beyond the grid
        self._no_skip, self._no_parts = np.zeros(0, np.bool_), np.zeros((0, 0))
        self._compiled = False

    @property
    def beyond(self) -> int:
        """How many observation states of the last :meth:`step` lie beyond the grid."""
        return int(self.counts[0])

    def lookup(self, states: np.ndarray, phi: np.ndarray, outside: np.ndarray) -> None:
        """phi and the outside flags of ``states`` ``(N, n)`` into ``phi``, ``outside`` ``(N,)``."""
        self._lookup(self._flat, *self._grid, states, phi, outside)

    def step(self, *arrays: Any, skip: np.ndarray | None = None, step_parts: np.ndarray | None = None) -> int:
        """:func:`vec_step` with this transform and TTR (lookup included); ``arrays`` are its arguments from
        ``states`` to ``sums``, in order, then ``skip`` (default: none) and ``step_parts`` (default: not
        written). :attr:`beyond` then counts the states beyond the grid."""
        n = len(arrays[0])
        if skip is None or step_parts is None:
            if self._no_skip.shape[0] != n:
                self._no_skip, self._no_parts = np.zeros(n, np.bool_), np.zeros((0, n))
            skip = self._no_skip if skip is None else skip
            step_parts = self._no_parts if step_parts is None else step_parts
        if self._compiled:
            return vec_step(self.kind, self.numbers, self.terms, self._grid, self._flat, *arrays, self.sum_rows,
                            self.counts, skip, step_parts)
        with compile_notice("the fused TTR reward kernel"):
            ended = vec_step(self.kind, self.numbers, self.terms, self._grid, self._flat, *arrays, self.sum_rows,
                             self.counts, skip, step_parts)
        self._compiled = True
        return ended


def fused_reward(transform: Any, ttr: Any) -> FusedVecReward | None:
    """The compiled vector-env reward of ``transform`` on ``ttr``, or None where it does not apply
    (a transform of another package, a decomposed or per-goal TTR, an outside policy other than clamp)."""
    from ttr_core.artifact.ttr import TTRFunction

    if not isinstance(transform, FormulaTransform) or type(ttr) is not TTRFunction:
        return None
    if ttr.grid.ndim not in KERNELS or ttr.outside != "clamp":
        return None
    return FusedVecReward(transform, ttr)
