"""A unicycle whose speed is driven by a bounded acceleration: a third-party ttr-shaping plugin.

State ``(x, y, theta, v)``, controls ``(a, omega)``::

    dx/dt = v cos(theta)    dy/dt = v sin(theta)
    dtheta/dt = omega       dv/dt = a

with ``|a| <= max_accel`` and ``|omega| <= max_turn_rate``. The speed range
comes from the grid (e.g. ``v`` in ``[0, 1]``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.plugins.hookspecs import hookimpl
from ttr_core.problem.dynamics import ControlAffineDynamics


@dataclass(frozen=True)
class Unicycle(ControlAffineDynamics):
    """Unicycle with bounded acceleration and turn rate.

    Args:
        max_accel: bound on ``|a|`` in m/s^2.
        max_turn_rate: bound on ``|omega|`` in rad/s.
    """

    max_accel: float = 0.5
    max_turn_rate: float = 1.0

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "theta", "v")
    control_names: ClassVar[tuple[str, ...]] = ("a", "omega")

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        bound = np.array([self.max_accel, self.max_turn_rate])
        return -bound, bound

    def drift(self, states: np.ndarray) -> np.ndarray:
        theta, v = states[:, 2], states[:, 3]
        zero = np.zeros_like(v)
        return np.stack([v * np.cos(theta), v * np.sin(theta), zero, zero], axis=1)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        jac = np.zeros((states.shape[0], 4, 2))
        jac[:, 3, 0] = 1.0  # a drives v
        jac[:, 2, 1] = 1.0  # omega drives theta
        return jac


@hookimpl
def ttr_register_models() -> dict[str, type]:
    """Register the model under the name configs use: ``model: {name: unicycle}``."""
    return {"unicycle": Unicycle}
