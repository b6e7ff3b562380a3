"""Built-in plugins of ttr-shaping: models, solvers, and reward transforms (the tasks are :mod:`ttr_tasks`).

They are registered through :func:`ttr_core.plugins.registry.get_plugin_manager` exactly as
third-party plugins are; most users reach them by name in a config (``model: {name:
dubins}``). The classes are public too (:data:`__all__`, docs/api.md), for use from
Python; they load lazily, so ``import ttr_plugins`` imports neither numba kernels,
torch, casadi nor pybullet.
"""

from __future__ import annotations

from ttr_core.lazy import lazy_exports

_LAZY = {
    # models
    "DubinsCar": "ttr_plugins.models.dubins",
    "DifferentialDrive": "ttr_plugins.models.diff_drive",
    "Car5D": "ttr_plugins.models.car5d",
    "PlanarQuadrotor": "ttr_plugins.models.quadrotor",
    "Isotropic": "ttr_plugins.models.simple",
    "DoubleIntegrator": "ttr_plugins.models.simple",
    "CasadiDynamics": "ttr_plugins.models.casadi_model",
    # solvers
    "SemiLagrangianSolver": "ttr_plugins.solvers.semi_lagrangian",
    "LaxFriedrichsSolver": "ttr_plugins.solvers.lax_friedrichs",
    "ValueIterationSolver": "ttr_plugins.solvers.value_iteration",
    # reward transforms
    "TTRShapedReward": "ttr_plugins.transforms.rewards",
    "TTRProgressReward": "ttr_plugins.transforms.shaping",
    "PotentialShaping": "ttr_plugins.transforms.shaping",
    "DistanceReward": "ttr_plugins.transforms.rewards",
    "DistanceProgressReward": "ttr_plugins.transforms.shaping",
    "DistancePotentialShaping": "ttr_plugins.transforms.shaping",
    "SparseReward": "ttr_plugins.transforms.rewards",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _LAZY)
