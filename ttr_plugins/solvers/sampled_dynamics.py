"""The dynamics as the compiled solver kernels read them: ``f`` sampled on grid cells.

One type, :class:`DynamicsSamples`, serves every solver: Lax-Friedrichs evaluates
``min_a p . f(s, a)`` from it in closed form (box or ball controls) or over the samples,
and the semi-Lagrangian solver builds its landing points from it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ttr_core.problem.dynamics import (  # noqa: F401 (re-exported)
    ControlAffineDynamics,
    Dynamics,
    control_points,
    sampled_derivatives,
)

AFFINE_BOX, AFFINE_BALL, SAMPLED = 0, 1, 2
"""``DynamicsSamples.mode``: ``f0 + G a`` with box or ball controls, or ``f(s, a_k)`` per sampled control."""



@dataclass(frozen=True)
class DynamicsSamples:
    """``f`` sampled on ``M`` cells (the whole grid or a slab), in the form the compiled kernels read.

    Attributes:
        mode: :data:`AFFINE_BOX`, :data:`AFFINE_BALL` or :data:`SAMPLED`.
        f0: drift, shape ``(M, n)`` (affine; else a ``(1, n)`` dummy).
        G: control Jacobian, shape ``(M, n, m)`` (affine; else a dummy).
        F: ``f(s, a_k)``, shape ``(M, K, n)`` (sampled; else a dummy).
        uc, ur: centre and half-width of the control box, ``(m,)`` (affine; a ball's radius is ``ur[0]``).
    """

    mode: int
    f0: np.ndarray
    G: np.ndarray
    F: np.ndarray
    uc: np.ndarray
    ur: np.ndarray

    @classmethod
    def of(cls, model: Dynamics, states: np.ndarray, controls: np.ndarray) -> DynamicsSamples:
        """Samples of ``model`` at ``states`` ``(N, n)``; ``controls`` ``(K, m)`` serve sampled models."""
        n = states.shape[1]
        if isinstance(model, ControlAffineDynamics):
            lo, hi = (np.asarray(b, dtype=float) for b in model.control_bounds)
            f0 = np.ascontiguousarray(model.drift(states), dtype=float)
            G = np.ascontiguousarray(model.control_jacobian(states), dtype=float)
            mode = AFFINE_BALL if model.control_set == "ball" else AFFINE_BOX
            return cls(mode, f0, G, np.zeros((1, 1, n)), (hi + lo) / 2, (hi - lo) / 2)
        F = np.ascontiguousarray(sampled_derivatives(model, states, controls), dtype=float)
        return cls(SAMPLED, np.zeros((1, n)), np.zeros((1, n, 1)), F, np.zeros(1), np.zeros(1))

    @property
    def fields(self) -> list[np.ndarray]:
        """The per-cell arrays, each with one row per cell."""
        return [self.F] if self.mode == SAMPLED else [self.f0, self.G]

    def restricted(self, cut: Callable[[np.ndarray], np.ndarray]) -> DynamicsSamples:
        """The samples with ``cut`` (per-cell array ``(M, ...)`` -> ``(M', ...)``) applied to each field."""
        if self.mode == SAMPLED:
            return DynamicsSamples(self.mode, self.f0, self.G, cut(self.F), self.uc, self.ur)
        return DynamicsSamples(self.mode, cut(self.f0), cut(self.G), self.F, self.uc, self.ur)


def control_set_samples(model: Dynamics, points: int | None) -> np.ndarray:
    """The finite control set of the minimum, shape ``(K, m)``; ball controls are mapped onto the sphere."""
    samples = model.control_samples(control_points(model, points))
    if isinstance(model, ControlAffineDynamics) and model.control_set == "ball":
        lo, hi = (np.asarray(b, dtype=float) for b in model.control_bounds)
        centre, radius = (hi + lo) / 2, (hi - lo)[0] / 2
        offsets = samples - centre
        norms = np.linalg.norm(offsets, axis=1, keepdims=True)
        keep = norms[:, 0] > 0
        samples = np.vstack([centre[None, :], centre + radius * offsets[keep] / norms[keep]])
        samples = np.unique(np.round(samples, 12), axis=0)
    return samples
