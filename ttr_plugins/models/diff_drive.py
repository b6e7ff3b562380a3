"""A differential-drive robot: the Dubins car with the speed as a control, so it can turn in place."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.dynamics import ControlAffineDynamics


@dataclass(frozen=True)
class DifferentialDrive(ControlAffineDynamics):
    """Unicycle kinematics with bounded speed and turn rate:

    ``dx/dt = v cos(theta)``, ``dy/dt = v sin(theta)``, ``dtheta/dt = omega``,
    ``min_speed <= v <= max_speed``, ``|omega| <= max_turn_rate``.

    With ``min_speed = max_speed`` it is Eq. (3d_car), the paper's Dubins car. With
    ``min_speed = 0`` (the default) it can stop and turn in place, as a TurtleBot can, so
    no state next to a wall is "unreachable" only because the turning circle does not fit:
    its TTR is at most the Dubins car's, everywhere.

    Args:
        max_speed: upper bound on ``v`` (m/s).
        min_speed: lower bound on ``v`` (m/s), at least 0.
        max_turn_rate: bound on ``|omega|`` (rad/s).

    Example:
        >>> robot = DifferentialDrive()
        >>> robot.f(np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 1.0]])).tolist()   # turning in place
        [[0.0, 0.0, 1.0]]
    """

    max_speed: float = 1.0
    min_speed: float = 0.0
    max_turn_rate: float = 1.0

    state_names: ClassVar[tuple[str, ...]] = ("x", "y", "theta")
    control_names: ClassVar[tuple[str, ...]] = ("v", "omega")

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_speed <= self.max_speed:
            from ttr_core.errors import ConfigError

            raise ConfigError(
                f"diff_drive needs 0 <= min_speed <= max_speed; got min_speed={self.min_speed}, "
                f"max_speed={self.max_speed}", field="model.params.min_speed", value=self.min_speed,
            )  # fmt: skip

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array([self.min_speed, -self.max_turn_rate]), np.array([self.max_speed, self.max_turn_rate])

    def state_dependence(self) -> tuple[int, ...]:
        return (2,)  # theta

    def drift(self, states: np.ndarray) -> np.ndarray:
        return np.zeros_like(states)

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        jac = np.zeros((states.shape[0], 3, 2))
        jac[:, 0, 0] = np.cos(states[:, 2])
        jac[:, 1, 0] = np.sin(states[:, 2])
        jac[:, 2, 1] = 1.0
        return jac
