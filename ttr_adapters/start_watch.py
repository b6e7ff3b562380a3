"""One warning the first time an episode starts where the TTR is unreachable.

Where the approximate model cannot reach the goal, phi is infinite, and the lookup reads
the TTR's cap there (the largest finite value, :mod:`ttr_core.artifact.ttr`): the same
number at every such state. A reward that reads phi then gives no direction from there: the
paper's ``ttr`` pays a constant penalty a step, and a progress reward pays nothing until the
robot happens into the reachable set. A few such starts are normal for a model that cannot
turn in place (a car facing a wall within its turning radius). Most of them mean the model
cannot do what the robot does, or the obstacles or the grid are wrong: on the benchmark, the
paper's Dubins car could not leave the start area of two layouts (``docs/results.md``, "The
TTRs behind the rewards"). Every wrapper passes its reset states and their phi here; the
first that reads the cap gets one :class:`UnreachableStartWarning`, with how many did.

Example:
    >>> import warnings
    >>> watch = StartWatch(cap=17.4, names=("x", "y", "theta"))
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     watch.check(np.array([[0.0, -3.5, 1.6], [0.5, -3.5, 0.2]]), np.array([9.1, 17.4]))
    >>> "1 of 2 episode start(s)" in str(caught[0].message)
    True
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from ttr_core.runtime.arrays import host_array


class UnreachableStartWarning(UserWarning):
    """An episode started where the TTR is unreachable: phi reads the cap, and the reward gives no direction."""


class StartWatch:
    """Warns once per wrapper when reset states read the TTR's cap.

    Args:
        cap: the value the lookup reads where the TTR is unreachable; None (a TTR with no
            unreachable cell, or none to tell) watches nothing.
        names: the model's state names ``(n,)``, for the message.
    """

    def __init__(self, cap: float | None, names: Sequence[str]) -> None:
        self.cap, self.names = cap, tuple(names)
        self.warned = cap is None

    @classmethod
    def for_ttr(cls, ttr: Any, names: Sequence[str]) -> StartWatch:
        """The watch of ``ttr``: its cap where some cell of its grid is unreachable (``values`` has ``+inf``)."""
        values = getattr(ttr, "values", None)
        unreachable = isinstance(values, np.ndarray) and bool(np.isposinf(values).any())
        return cls(float(ttr.cap) if unreachable else None, names)

    def check(self, states: Any, phi: Any) -> None:
        """Reset states ``(N, n)`` and their phi ``(N,)`` (numpy or torch)."""
        if self.warned:
            return
        phi = host_array(phi).reshape(-1)
        at_cap = phi >= self.cap * (1.0 - 1e-6)  # a float32 phi (rsl-rl, torch) rounds the cap down
        if not at_cap.any():
            return
        self.warned = True
        rows = host_array(states)
        first = rows.reshape(len(phi), -1)[int(np.flatnonzero(at_cap)[0])]
        shown = ", ".join(f"{name}={value:.3g}" for name, value in zip(self.names, first, strict=False))
        warnings.warn(
            f"{int(at_cap.sum())} of {len(phi)} episode start(s) lie where the TTR is unreachable ({shown}): phi "
            f"reads the cap, {self.cap:.4g}, the same at every such state, so a reward that reads phi gives no "
            "direction from there. A few (a car facing a wall within its turning radius) are normal; most of the "
            "start area means the model cannot do what the robot does, or the obstacles or the grid are wrong "
            "(docs/reliability.md; shown once per wrapper)",
            UnreachableStartWarning, stacklevel=3)
