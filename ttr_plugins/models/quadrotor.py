"""The paper's 6-D planar quadrotor, Eq. (6d_quad)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ttr_core.problem.dynamics import ControlAffineDynamics


@dataclass(frozen=True)
class PlanarQuadrotor(ControlAffineDynamics):
    """Quadrotor flying in the vertical x-z plane by pitching, Eq. (6d_quad).

    State ``(x, v_x, z, v_z, psi, omega)``, controls the two rotor thrusts
    ``(T1, T2)`` in ``[min_thrust, max_thrust]``::

        dx/dt     = v_x
        dv_x/dt   = -C_D^v v_x / m + (T1 + T2) sin(psi) / m
        dz/dt     = v_z
        dv_z/dt   = -(m g + C_D^v v_z) / m + (T1 + T2) cos(psi) / m
        dpsi/dt   = omega
        domega/dt = -C_D^psi omega / I_yy + l T1 / I_yy - l T2 / I_yy

    Defaults are those of the literature the paper builds on; ``max_thrust``
    is ``1.5 m g = 18.39 N``.

    Attributes:
        default_subsystems: the paper's overlapping split (x, v_x, psi, omega)
            and (z, v_z, psi, omega); both are closed under Eq. (6d_quad).

    Example:
        >>> quad = PlanarQuadrotor()
        >>> hover = quad.mass * quad.gravity / 2
        >>> np.round(quad.f(np.zeros((1, 6)), np.array([[hover, hover]])), 12).tolist()
        [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]]
    """

    mass: float = 1.25
    gravity: float = 9.81
    drag_translational: float = 0.25
    drag_rotational: float = 0.02255
    inertia: float = 0.03
    arm_length: float = 0.5
    min_thrust: float = 0.0
    max_thrust: float = 18.39

    state_names: ClassVar[tuple[str, ...]] = ("x", "v_x", "z", "v_z", "psi", "omega")
    control_names: ClassVar[tuple[str, ...]] = ("T1", "T2")
    default_subsystems: ClassVar[tuple[tuple[int, ...], ...]] = ((0, 1, 4, 5), (2, 3, 4, 5))

    @property
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(2, float(self.min_thrust)), np.full(2, float(self.max_thrust))

    def state_dependence(self) -> tuple[int, ...]:
        return (1, 3, 4, 5)  # v_x, v_z, psi, omega: not the position

    def drift(self, states: np.ndarray) -> np.ndarray:
        v_x, v_z, omega = states[:, 1], states[:, 3], states[:, 5]
        m = self.mass
        return np.stack(
            [
                v_x,
                -self.drag_translational * v_x / m,
                v_z,
                -(m * self.gravity + self.drag_translational * v_z) / m,
                omega,
                -self.drag_rotational * omega / self.inertia,
            ],
            axis=1,
        )

    def control_jacobian(self, states: np.ndarray) -> np.ndarray:
        psi = states[:, 4]
        jac = np.zeros((states.shape[0], 6, 2))
        jac[:, 1, :] = (np.sin(psi) / self.mass)[:, None]
        jac[:, 3, :] = (np.cos(psi) / self.mass)[:, None]
        jac[:, 5, 0] = self.arm_length / self.inertia
        jac[:, 5, 1] = -self.arm_length / self.inertia
        return jac
