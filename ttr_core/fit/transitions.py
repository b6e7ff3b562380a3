"""Observed env steps ``s -> s'`` in a model's coordinates, and robust statistics of how well a model explains them.

Used by :mod:`ttr_core.fit.model_fit` (``ttr fit``): the finite-difference derivative of each step,
where the model is evaluated, and which steps count as explained.

Example:
    >>> s = np.array([[0.0, 3.1]]); s2 = np.array([[0.1, -3.1]])
    >>> Transitions(s, s2, dt=0.1, periods={1: 2 * np.pi}).derivatives().round(3).tolist()
    [[1.0, 0.832]]
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ttr_core.errors import ConfigError


@dataclasses.dataclass(frozen=True)
class Transitions:
    """Observed steps ``s -> s'`` of an env, in the model's state coordinates.

    Args:
        states: ``s``, shape ``(T, n)``.
        next_states: ``s'``, shape ``(T, n)``.
        dt: the time one step takes, in the model's time unit.
        actions: the env's actions ``(T, m)`` where they are the model's controls, else None.
        periods: ``{dim: period}`` of periodic state dimensions (differences are wrapped).
    """

    states: np.ndarray
    next_states: np.ndarray
    dt: float
    actions: np.ndarray | None = None
    periods: dict[int, float] = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.states.ndim != 2 or self.states.shape != self.next_states.shape:
            raise ConfigError(f"transitions: states {self.states.shape} and next states {self.next_states.shape} "
                              "must both have shape (T, n)", field="states", value=self.states.shape)
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise ConfigError(f"dt={self.dt!r} must be a positive number: the time one env step takes in the "
                              "model's time unit (1 for a model in steps)", field="dt", value=self.dt)

    def steps(self) -> np.ndarray:
        """``s' - s`` ``(T, n)``, wrapped into ``[-period/2, period/2)`` on periodic dimensions."""
        delta = self.next_states - self.states
        for dim, period in self.periods.items():
            delta[:, dim] = (delta[:, dim] + period / 2) % period - period / 2
        return delta

    def derivatives(self) -> np.ndarray:
        """The finite-difference ``ds/dt`` ``(T, n)``."""
        return self.steps() / self.dt

    def points(self, at: str) -> np.ndarray:
        """Where ``f`` is evaluated: ``"start"`` (``s``, exact for an explicit-Euler env) or
        ``"midpoint"`` (``s + (s' - s) / 2``, second order for a continuous-time env)."""
        return self.states if at == "start" else self.states + self.steps() / 2


def robust_sigma(residuals: np.ndarray, axis: int | None = None, floor: float = 1e-3) -> Any:
    """The residuals' spread, robust to outliers: 1.4826 times the median absolute deviation
    (over all values, or along ``axis``), at least ``floor`` (residuals are in units of the
    derivative's spread, so an exact fit is not mistaken for no spread at all)."""
    values = np.asarray(residuals, dtype=float)
    flat = values.ravel() if axis is None else values
    centre = np.median(flat, axis=axis if axis is not None else None, keepdims=axis is not None)
    spread = 1.4826 * np.median(np.abs(flat - centre), axis=axis)
    return np.maximum(spread, floor) if axis is not None else max(float(spread), floor)


def score(weighted: np.ndarray) -> float:
    """How well ``f`` explains the steps, for choosing where it is evaluated: the mean log of
    each state's robust residual spread ``(T, n)``, so that a state explained exactly (an
    explicit-Euler env read at the step's start) counts for what it is."""
    return float(np.mean(np.log(robust_sigma(weighted, axis=0, floor=1e-6))))


def inliers(residuals: np.ndarray, weights: np.ndarray, k: float = 3.0, share: float = 0.1) -> np.ndarray:
    """Steps ``(T,)`` that ``f`` explains: in every state, the weighted residual ``(T, n)`` is within
    ``k`` robust sigmas of that state's, or within ``share`` of the derivative's spread (a small,
    systematic residual, such as a car's chord against its heading, is no outlier)."""
    weighted = residuals * weights
    return (np.abs(weighted) <= np.maximum(k * robust_sigma(weighted, axis=0), share)).all(axis=1)
