"""Reference models with closed-form TTR: isotropic motion and the double integrator.

They serve as solver test problems and as minimal examples of a model plugin.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.errors import ConfigError
from ttr_core.problem.dynamics import ControlAffineDynamics

MAX_DIM = 16
"""The most dimensions of :class:`Isotropic` (no grid of more fits in memory)."""


@dataclass(frozen=True)
class Isotropic(ControlAffineDynamics):
    """``ds/dt = u`` with ``|u|_2 <= max_speed`` in ``dim`` dimensions.

    Its TTR to a goal is the (obstacle-avoiding) distance divided by ``max_speed``.

    Example:
        >>> Isotropic(dim=2, max_speed=2.0).partial_max_magnitudes(np.zeros((1, 2))).tolist()
        [[2.0, 2.0]]
    """

    dim: int = 2
    max_speed: float = 1.0
    control_set: ClassVar[str] = "ball"

    def __post_init__(self) -> None:
        if not 1 <= self.dim <= MAX_DIM:
            raise ConfigError(f"isotropic model: dim={self.dim} must be between 1 and {MAX_DIM} (a grid of more "
                              "dimensions cannot be solved)", field="model.params.dim", value=self.dim)

    @property
    def state_dim(self) -> int:  # type: ignore[override]
        return self.dim

    @property
    def state_names(self) -> tuple[str, ...]:  # type: ignore[override]
        return tuple(f"x{i}" for i in range(self.dim))

    @property
    def control_names(self) -> tuple[str, ...]:  # type: ignore[override]
        return tuple(f"u{i}" for i in range(self.dim))

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return -self.max_speed * np.ones(self.dim), self.max_speed * np.ones(self.dim)

    def state_dependence(self) -> tuple[int, ...]:
        return ()

    def drift(self, states: np.ndarray) -> np.ndarray:
        return np.zeros_like(states)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        return np.broadcast_to(np.eye(self.dim), (states.shape[0], self.dim, self.dim)).copy()


@dataclass(frozen=True)
class DoubleIntegrator(ControlAffineDynamics):
    """``x'' = u`` with ``|u| <= max_accel``: state ``(x, v)``.

    Minimum time to the origin (bang-bang, one switch) for ``max_accel = 1``:
    ``v + 2 sqrt(x + v^2/2)`` if ``x + v|v|/2 > 0``, else ``-v + 2 sqrt(-x + v^2/2)``.
    """

    max_accel: float = 1.0

    state_names: ClassVar[tuple[str, ...]] = ("x", "v")
    control_names: ClassVar[tuple[str, ...]] = ("u",)

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([-self.max_accel]), np.array([self.max_accel])

    def state_dependence(self) -> tuple[int, ...]:
        return (1,)  # v

    def drift(self, states: np.ndarray) -> np.ndarray:
        return np.stack([states[:, 1], np.zeros(states.shape[0])], axis=1)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        jac = np.zeros((states.shape[0], 2, 1))
        jac[:, 1, 0] = 1.0
        return jac
