"""Built-in approximate models, registered through the ``ttr_register_models`` hook."""

from __future__ import annotations

import importlib.util
from typing import Any

from ttr_core.plugins.hookspecs import hookimpl


@hookimpl
def ttr_register_models() -> dict[str, Any]:
    from ttr_plugins.models.car5d import Car5D
    from ttr_plugins.models.diff_drive import DifferentialDrive
    from ttr_plugins.models.dubins import DubinsCar
    from ttr_plugins.models.quadrotor import PlanarQuadrotor
    from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

    models: dict[str, Any] = {
        "dubins": DubinsCar,
        "diff_drive": DifferentialDrive,
        "car5d": Car5D,
        "planar_quadrotor": PlanarQuadrotor,
        "isotropic": Isotropic,
        "double_integrator": DoubleIntegrator,
    }
    if importlib.util.find_spec("casadi") is None:  # the casadi extra is optional: ttr_unavailable_plugins
        return models
    from ttr_plugins.models.casadi_model import CasadiDynamics

    models["casadi"] = CasadiDynamics.from_expressions
    return models


@hookimpl
def ttr_unavailable_plugins() -> dict[str, dict[str, str]]:
    if importlib.util.find_spec("casadi") is None:
        return {"model": {"casadi": 'pip install "ttr-shaping[casadi]" (CasADi-declared dynamics)'}}
    return {}
