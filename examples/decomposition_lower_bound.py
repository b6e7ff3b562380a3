"""What a decomposition's lower bound means, on a model whose TTRs are known in closed form.

A point moving at speed at most 1 in the plane (``isotropic``, ``|u|_2 <= 1``) to the square
goal ``|x|, |y| <= 0.1``. Its true TTR is the Euclidean distance to the square. Split into
the subsystems ``x`` and ``y`` (``model.decomposition: [[0], [1]]``), each one-dimensional
subsystem may use the full speed on its own axis, so its TTR is ``|x| - 0.1`` (resp. ``y``),
and the decomposed TTR is their maximum, the Chebyshev distance: never more than the true
TTR, equal to it on the axes, and ``1/sqrt(2)`` of it on the diagonals. That is the bound
the decomposed quadrotor's TTR gives too (docs/models/planar-quadrotor.md).

Run: python examples/decomposition_lower_bound.py
"""

from __future__ import annotations

import numpy as np

from ttr_core import TTRProblem

CONFIG = {
    "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
    "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [81, 81]},
    "goal": {"type": "box", "lower": [-0.1, -0.1], "upper": [0.1, 0.1]},
    "solver": {"name": "semi_lagrangian"},
}


def main() -> dict[str, float]:
    full = TTRProblem.from_config(CONFIG).solve()
    split = TTRProblem.from_config({**CONFIG, "model": {**CONFIG["model"], "decomposition": [[0], [1]]}}).solve()
    rng = np.random.default_rng(0)
    states = rng.uniform(-0.9, 0.9, (2000, 2))
    outside = np.maximum(np.abs(states) - 0.1, 0.0)
    euclid, chebyshev = np.linalg.norm(outside, axis=1), outside.max(axis=1)
    phi_full, phi_split = full(states), split(states)
    result = {
        "full vs Euclidean (mean abs error, s)": float(np.mean(np.abs(phi_full - euclid))),
        "decomposed vs Chebyshev (mean abs error, s)": float(np.mean(np.abs(phi_split - chebyshev))),
        "decomposed - full (max, s; <= 0 is a lower bound)": float(np.max(phi_split - phi_full)),
        "decomposed / full on the diagonal": float(split(np.array([[0.6, 0.6]]))[0] / full(np.array([[0.6, 0.6]]))[0]),
    }
    for name, value in result.items():
        print(f"{name}: {value:.4f}")
    return result


if __name__ == "__main__":
    main()
