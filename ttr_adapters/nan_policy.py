"""What a wrapper does with a state that has no value: NaN, or an infinite periodic coordinate.

Such a state has no phi (the lookup returns NaN, :mod:`ttr_core.artifact.multilinear`), and a NaN
reward poisons everything after it: the progress and potential forms carry it into the next
step, and under ``VecNormalize`` every later reward is NaN. ``state.nan`` says what happens:

* ``raise`` (the default): :class:`RuntimeStateError`, naming the state source, the env
  index and the step, at the first such state;
* ``warn``: one :class:`RuntimeStateWarning`, then every such state is read as the env's
  previous state (its phi and its coordinates; the unreachable cap where there is none, at
  a reset), so the step's shaping is 0 and its reward is the env's own plus, for the paper's
  ``ttr`` form, ``-phi`` of the previous state. ``info["ttr/nan_states"]`` counts them per env.

Every wrapper (single, vector, SB3, rsl-rl, PettingZoo) applies it, through
:class:`~ttr_adapters.batch.TTRRewardFunction` or the single-env step.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from ttr_core.errors import TTRError
from ttr_core.runtime.arrays import namespace


class RuntimeStateError(TTRError, ValueError):
    """A state read from the env has no value (NaN, or an infinite periodic coordinate)."""


class RuntimeStateWarning(UserWarning):
    """States without a value were read as the previous state (``state.nan: warn``)."""


class NaNPolicy:
    """``state.nan`` for one wrapper: checks phi of each step's states and counts the bad ones.

    Args:
        mode: ``"raise"`` or ``"warn"``.
        source: the state section, for messages (e.g. ``"state.source=obs, indices [0, 1]"``).
        cap: the value of a bad state that has no previous one.
    """

    def __init__(self, mode: str, source: str, cap: float) -> None:
        self.mode, self.source, self.cap = mode, source, float(cap)
        self.steps = 0
        self.counts: np.ndarray | None = None
        self._warned = False

    def _refuse(self, env: int, state: Any) -> None:
        raise RuntimeStateError(
            f"{self.source}: env {env} gave a state with no value at step {self.steps} (NaN, or an infinite "
            f"angle): {np.asarray(state).tolist()}. The env produced it; fix the env, or set state.nan: warn "
            "to read such a state as the previous one and count them in info['ttr/nan_states']")

    def _warn(self, total: int) -> None:
        if not self._warned:
            self._warned = True
            warnings.warn(f"{self.source}: {total} state(s) with no value (NaN, or an infinite angle) at step "
                          f"{self.steps}; read as the previous state (state.nan: warn), counted in "
                          "info['ttr/nan_states']", RuntimeStateWarning, stacklevel=4)

    def batch(self, states: Any, phi: Any, prev_states: Any, prev_ttr: Any, valid_prev: Any) -> tuple[Any, Any, Any]:
        """``(states, phi, counts)`` of a batch ``(N, n)``, ``(N,)``: unchanged when every phi is a number."""
        self.steps += 1
        xp = namespace(phi)
        bad = xp.isnan(phi)
        if self.counts is None or len(self.counts) != len(phi):
            self.counts = np.zeros(len(phi), dtype=np.int64)
        if not bool(bad.any()):
            return states, phi, self.counts
        rows = np.flatnonzero(np.asarray(bad.cpu() if hasattr(bad, "cpu") else bad))
        if self.mode == "raise":
            self._refuse(int(rows[0]), states[int(rows[0])].cpu() if hasattr(states, "cpu") else states[int(rows[0])])
        self.counts[rows] += 1
        self._warn(len(rows))
        fill: Any = self.cap  # no previous state (a reset): the unreachable cap
        if prev_ttr is not None:
            previous = xp.asarray(prev_ttr, phi.dtype)
            fill = previous if valid_prev is None else xp.where(xp.asarray(valid_prev, xp.bool), previous, self.cap)
        phi = xp.where(bad, fill, phi)
        if prev_states is not None:
            states = xp.where(bad[:, None], xp.asarray(prev_states, states.dtype), states)
        states = xp.where(xp.isnan(states), 0.0, states)  # no previous state (a reset): a number, unused by phi
        return states, phi, self.counts

    def one(self, state: np.ndarray, phi: float, prev_state: np.ndarray | None, prev_phi: float | None
            ) -> tuple[np.ndarray, float]:
        """``(state, phi)`` of one step: unchanged when phi is a number."""
        self.steps += 1
        if phi == phi:
            return state, phi
        if self.mode == "raise":
            self._refuse(0, state)
        self.counts = (self.counts if self.counts is not None else np.zeros(1, dtype=np.int64)) + 1
        self._warn(1)
        if prev_phi is None or prev_state is None:
            return np.nan_to_num(state, nan=0.0, posinf=0.0, neginf=0.0), self.cap
        return prev_state, prev_phi
