"""The compiled step of the numpy vector wrappers: SB3's :class:`~ttr_adapters.sb3.VecTTRReward` and gymnasium's
:class:`~ttr_adapters.gymnasium_vector.TTRRewardVector`.

Where it applies (:func:`fused_arrays`: a built-in transform, a plain TTR and ``state.nan:
raise``), each step's lookup, transform, episode sums and next-step previous values run as
one compiled call (:func:`~ttr_plugins.transforms.fused.vec_step`) instead of some twenty
numpy operations. The wrappers still read the states and the event flags themselves (every
state and event source works), and write the results to their info dicts.

The previous-step values and the episode sums live here, in buffers the kernel updates in
place. A step whose state has no TTR value (NaN) returns None without writing any of them:
the wrapper then takes its general path, which applies the NaN policy (``raise``).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ttr_plugins.transforms.fused import FLAG_ARRAY, FusedVecReward, fused_reward


class FusedResult(NamedTuple):
    """One step's output of :meth:`FusedArrays.step` (views of reused buffers: copy what is kept).

    Attributes:
        reward: the shaped reward ``(N,)`` (the env's where the step only reset the env).
        phi: phi of the state that ended each step ``(N,)`` (the transform's capped ``ttr`` part where it has one).
        parts: every part of the transform, then ``ttr`` where it is not one, ``(N,)`` each, in
            the order of the general path's :class:`~ttr_core.runtime.transform.RewardOutput`.
        totals: the episode sums ``(T, E)`` of the ``E`` envs whose episode ended, in env order; rows
            :attr:`FusedArrays.sum_names`.
    """

    reward: np.ndarray
    phi: np.ndarray
    parts: dict[str, np.ndarray]
    totals: np.ndarray


def fused_arrays(reward_fn: Any, num_envs: int) -> FusedArrays | None:
    """The compiled step of a wrapper's :class:`~ttr_adapters.batch.TTRRewardFunction`, or None where it does not
    apply (another NaN policy than ``raise``, a transform of another package, a per-goal or decomposed TTR)."""
    if reward_fn.nan_policy.mode != "raise":
        return None
    fused = fused_reward(reward_fn.transform, reward_fn.ttr)
    return None if fused is None else FusedArrays(fused, reward_fn, num_envs)


class FusedArrays:
    """Runs a numpy vector wrapper's reward for one step in compiled code; owns the previous-step buffers and
    the episode sums.

    Args:
        fused: the transform's :class:`~ttr_plugins.transforms.fused.FusedVecReward`.
        reward_fn: the wrapper's reward function (its gamma and grid watch).
        num_envs: ``N``.

    Attributes:
        prev_states, prev_phi: the previous step's states ``(N, n)`` and their phi ``(N,)``.
        sum_names: the rows of the episode sums (those of :class:`~ttr_adapters.episodes.EpisodeSums`).
    """

    def __init__(self, fused: FusedVecReward, reward_fn: Any, num_envs: int) -> None:
        self.fused, self.reward_fn, n = fused, reward_fn, num_envs
        self.gamma = float(reward_fn.gamma)
        self.sum_names = list(fused.sum_names)
        self._step_names = list(fused.parts[:-1])  # the kernel's part rows; the last part is reward_original
        self.prev_states = np.zeros((n, reward_fn.ttr.grid.ndim))
        self.prev_phi, self.prev_valid = np.zeros(n), np.zeros(n, dtype=bool)
        self.sums = np.zeros((len(self.sum_names), n))
        self._out = np.empty((2 + len(self.sum_names), n))
        self._step_parts = np.empty((len(self._step_names), n))
        self._no_flags = np.zeros(n, dtype=bool)

    def start(self, states: np.ndarray, phi: np.ndarray) -> None:
        """A new start of every env (the vector env's reset): ``states`` ``(N, n)`` with phi ``(N,)``; the sums restart."""
        self.prev_states[:] = states
        self.prev_phi[:] = phi
        self.prev_valid[:] = True
        self.sums[:] = 0.0

    def step(self, states: np.ndarray, final_states: np.ndarray | None, done: np.ndarray, time_outs: np.ndarray,
             goal: np.ndarray, collided: np.ndarray, env_reward: np.ndarray, *, reset_known: bool,
             skip: np.ndarray | None = None) -> FusedResult | None:
        """One step of the ``N`` envs, or None where a state has no TTR value (nothing is written then).

        Args:
            states: the states of the step's observation ``(N, n)`` (the reset state where an env's
                episode ended, if ``reset_known``).
            final_states: the state that ended each done env's episode ``(N, n)`` (read where ``done``),
                or None where ``states`` holds it.
            done, time_outs: ``(N,)`` flags: the episode ended; it ended by its time limit.
            goal, collided: the step's event flags ``(N,)``.
            env_reward: the env's reward ``(N,)``.
            reset_known: ``states`` holds the reset states (the next step's previous ones); else an env
                whose episode ended has no previous state at its next step.
            skip: ``(N,)`` the envs whose step only reset them (a ``NEXT_STEP`` vector env), or None.
        """
        states = np.ascontiguousarray(states, dtype=np.float64)
        final = states if final_states is None else np.ascontiguousarray(final_states, dtype=np.float64)
        out, step_parts = self._out, self._step_parts
        ended = self.fused.step(
            states, final, final_states is not None, _flags(done), _flags(time_outs), FLAG_ARRAY, _flags(goal),
            FLAG_ARRAY, _flags(collided), np.asarray(env_reward, dtype=np.float64), self.gamma, self.prev_phi,
            self.prev_valid, self.prev_states, reset_known, out, self.sums,
            skip=self._no_flags if skip is None else _flags(skip), step_parts=step_parts,
        )  # fmt: skip
        if ended < 0:
            return None
        watch = self.reward_fn.grid_watch
        if self.fused.beyond and not watch.warned:  # which states: a lookup of their own, once per wrapper
            phi, outside = np.empty(len(states)), np.empty(len(states), dtype=bool)
            self.fused.lookup(states, phi, outside)
            watch.check(states, outside)
        parts = dict(zip(self._step_names, step_parts, strict=True))
        env_reward = np.asarray(env_reward, dtype=np.float64)
        parts["reward_original"] = env_reward if skip is None else np.where(skip, 0.0, env_reward)
        if "ttr" not in parts:  # as TTRRewardFunction adds it
            parts["ttr"] = out[1] if skip is None or not skip.any() else np.where(skip, 0.0, out[1])
        return FusedResult(out[0], out[1], parts, out[2:, :ended])


def _flags(values: np.ndarray) -> np.ndarray:
    """``values`` as a bool array ``(N,)`` (a view where they already are)."""
    return np.asarray(values, dtype=bool).reshape(-1)
