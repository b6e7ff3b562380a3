"""The paper's 3-D Dubins car, Eq. (3d_car)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.dynamics import ControlAffineDynamics


@dataclass(frozen=True)
class DubinsCar(ControlAffineDynamics):
    """Constant-speed car turning at a bounded rate, Eq. (3d_car):

    ``dx/dt = v cos(theta)``, ``dy/dt = v sin(theta)``, ``dtheta/dt = omega``,
    ``|omega| <= max_turn_rate``.

    Args:
        speed: forward speed ``v`` in m/s.
        max_turn_rate: bound on ``|omega|`` in rad/s.

    Example:
        >>> car = DubinsCar()
        >>> car.f(np.array([[0.0, 0.0, 0.0]]), np.array([[1.0]])).tolist()
        [[1.0, 0.0, 1.0]]
    """

    speed: float = 1.0
    max_turn_rate: float = 1.0

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "theta")
    control_names: ClassVar[tuple[str, ...]] = ("omega",)

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([-self.max_turn_rate]), np.array([self.max_turn_rate])

    def state_dependence(self) -> tuple[int, ...]:
        return (2,)  # theta

    def drift(self, states: np.ndarray) -> np.ndarray:
        theta = states[:, 2]
        return np.stack([self.speed * np.cos(theta), self.speed * np.sin(theta), np.zeros_like(theta)], axis=1)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        jac = np.zeros((states.shape[0], 3, 1))
        jac[:, 2, 0] = 1.0
        return jac
