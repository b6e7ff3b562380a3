"""The paper's 5-D car, Eq. (5d_car): the Dubins car with speed and turn rate as states."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.dynamics import ControlAffineDynamics


@dataclass(frozen=True)
class Car5D(ControlAffineDynamics):
    """Car whose speed ``v`` and turn rate ``omega`` are driven by bounded accelerations, Eq. (5d_car):

    ``dx/dt = v cos(theta)``, ``dy/dt = v sin(theta)``, ``dtheta/dt = omega``,
    ``dv/dt = a_v``, ``domega/dt = a_omega``.

    The bounds on ``v`` and ``omega`` themselves come from the state grid: the
    solver never lets a path leave the grid, so a grid with ``v`` in
    ``[0, 1]`` means the car never reverses and never exceeds 1 m/s.

    Args:
        max_linear_accel: bound on ``|a_v|`` in m/s^2.
        max_angular_accel: bound on ``|a_omega|`` in rad/s^2.

    Example:
        >>> car = Car5D(max_linear_accel=0.5, max_angular_accel=2.0)
        >>> car.f(np.array([[0.0, 0.0, 0.0, 1.0, 0.5]]), np.array([[0.5, -2.0]])).tolist()
        [[1.0, 0.0, 0.5, 0.5, -2.0]]
    """

    max_linear_accel: float = 1.0
    max_angular_accel: float = 1.0

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "theta", "v", "omega")
    control_names: ClassVar[tuple[str, ...]] = ("a_v", "a_omega")

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        bound = np.array([self.max_linear_accel, self.max_angular_accel])
        return -bound, bound

    def state_dependence(self) -> tuple[int, ...]:
        return (2, 3, 4)  # theta, v, omega

    def drift(self, states: np.ndarray) -> np.ndarray:
        theta, v, omega = states[:, 2], states[:, 3], states[:, 4]
        zero = np.zeros_like(v)
        return np.stack([v * np.cos(theta), v * np.sin(theta), omega, zero, zero], axis=1)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        jac = np.zeros((states.shape[0], 5, 2))
        jac[:, 3, 0] = 1.0
        jac[:, 4, 1] = 1.0
        return jac
