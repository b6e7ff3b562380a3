"""Declare the Dubins car in CasADi from Python, solve its TTR, and compare with the built-in model.

The same model as ``examples/casadi_dubins.yaml`` (the config-file route): three states,
one control, ``f`` as expression strings with a constant. Both routes give the model class
``AffineCasadiDynamics`` (the expressions are affine in the control, so the solvers use
the exact optimal control), and its TTR matches the built-in ``DubinsCar``'s.

Run: python examples/casadi_from_python.py
"""

from __future__ import annotations

import math

import numpy as np

from ttr_core import Box, Grid
from ttr_plugins.models.casadi_model import CasadiDynamics
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.solvers.semi_lagrangian import SemiLagrangianSolver


def main(shape: tuple[int, int, int] = (41, 41, 24)) -> float:
    model = CasadiDynamics.from_expressions(
        states=["x", "y", "theta"], controls=["omega"], f=["v*cos(theta)", "v*sin(theta)", "omega"],
        constants={"v": 1.0}, control_lower=[-1.0], control_upper=[1.0],
    )  # fmt: skip
    grid = Grid((-3.0, -3.0, -math.pi), (3.0, 3.0, math.pi), shape, periodic=(2,))
    goal = Box((1.7, 1.7, 0.45), (2.3, 2.3, 1.05))
    solver = SemiLagrangianSolver()
    casadi_phi = solver.solve(model, grid, goal, tol=1e-4)
    builtin_phi = solver.solve(DubinsCar(speed=1.0, max_turn_rate=1.0), grid, goal, tol=1e-4)
    gap = float(np.max(np.abs(casadi_phi.values - builtin_phi.values)))
    state = np.array([[0.0, -2.0, math.pi / 2]])
    print(f"{type(model).__name__}: phi{state[0].tolist()} = {casadi_phi(state)[0]:.3f} s "
          f"(built-in DubinsCar {builtin_phi(state)[0]:.3f} s); largest difference on the grid {gap:.1e} s")
    return gap


if __name__ == "__main__":
    main()
