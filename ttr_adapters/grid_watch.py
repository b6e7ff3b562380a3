"""One warning the first time an env's state lies beyond the TTR grid.

Beyond a non-periodic bound the lookup clamps (the artifact's default ``outside`` policy):
phi there is the value at the grid's edge. Where the edge is a velocity the robot can exceed,
that reads a state the model cannot recover from as one it can, and a learner exploits it
(``docs/results.md``: a quadrotor climbing at 5.75 m/s on a grid that stopped at 4 learned to
fly into the slab). Every wrapper passes the lookup's ``outside`` flags here; the first
outside state gets one :class:`OutsideGridWarning` naming the dimension, the value and the
grid's range, and saying how to fix it. A state with no value (a NaN, or an infinite angle on a
periodic axis) is not beyond the grid: it is the NaN policy's (:mod:`ttr_adapters.nan_policy`),
which raises or reads it as the previous state, so it gets no warning here (the lookup flags it
as outside, since no cell holds it).

Example:
    >>> import warnings
    >>> from ttr_core.problem.grid import Grid
    >>> watch = GridWatch(Grid((0.0, -4.0), (1.0, 4.0), (5, 5)), ("z", "vz"))
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     watch.check(np.array([[0.5, 5.75]]), np.array([True]))
    >>> "vz (dimension 1) = 5.75" in str(caught[0].message)
    True
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from ttr_core.problem.grid import Grid
from ttr_core.runtime.arrays import host_array


class OutsideGridWarning(UserWarning):
    """An env's state lay beyond the TTR grid, where phi is read at the grid's edge."""


class GridWatch:
    """Warns once per wrapper when a state leaves the grid.

    Args:
        grid: the TTR grid.
        names: the model's state names ``(n,)``, for the message.
    """

    def __init__(self, grid: Grid, names: Sequence[str]) -> None:
        self.grid, self.names = grid, tuple(names)
        self.warned = False

    def check(self, states: Any, outside: Any) -> None:
        """``states`` ``(N, n)`` (numpy or torch) with the lookup's ``outside`` flags ``(N,)``."""
        if self.warned or not bool(outside.any()):
            return
        flags, rows = host_array(outside, bool), host_array(states)
        flags = flags & self._have_values(rows)
        if flags.any():
            self._warn(rows[int(np.flatnonzero(flags)[0])], int(flags.sum()), len(flags))

    def check_one(self, state: np.ndarray, outside: bool) -> None:
        """One state ``(n,)`` and its flag (the single-env path: one bool test per step)."""
        if outside and not self.warned:
            state = np.asarray(state, dtype=float)
            if self._have_values(state[None])[0]:
                self._warn(state, 1, 1)

    def _have_values(self, rows: np.ndarray) -> np.ndarray:
        """``(N,)``: the rows ``(N, n)`` with a value, neither NaN nor an infinite angle (those are the NaN
        policy's, not beyond the grid)."""
        periodic = list(self.grid.periodic)
        return ~np.isnan(rows).any(axis=1) & np.isfinite(rows[:, periodic]).all(axis=1)

    def _warn(self, state: np.ndarray, count: int, total: int) -> None:
        self.warned = True
        lower, upper = np.asarray(self.grid.lower), np.asarray(self.grid.upper)
        width = min(len(self.names), len(state), len(lower))
        beyond = [d for d in range(width) if d not in self.grid.periodic
                  and not lower[d] <= state[d] <= upper[d]]
        dim = beyond[0] if beyond else 0
        name = self.names[dim] if dim < len(self.names) else f"s[{dim}]"
        value, bound = float(state[dim]), float(lower[dim] if state[dim] < lower[dim] else upper[dim])
        shown = f"{value:.4g}"
        if shown == f"{bound:.4g}":  # beyond by a rounding: a float32 observation at the bound (-1.2 reads -1.2000000477)
            shown = f"{value!r}, {abs(value - bound):.2g} beyond the bound (an observation stored in float32 at the " \
                    "bound rounds beyond it)"
        warnings.warn(
            f"{count} of {total} state(s) lie beyond the TTR grid: {name} (dimension {dim}) = {shown}, "
            f"outside the grid's [{lower[dim]:.4g}, {upper[dim]:.4g}]. phi there is read at the grid's edge "
            f"(clamped), which can reward what the model cannot do; widen grid.lower / grid.upper to the range "
            "the env reaches (shown once per wrapper)", OutsideGridWarning, stacklevel=4)
