"""Built-in approximate models, registered through the ``ttr_register_models`` hook."""

from __future__ import annotations

from ttr_core.hookspecs import hookimpl


@hookimpl
def ttr_register_models() -> dict[str, type]:
    from ttr_plugins.models.dubins import DubinsCar
    from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

    return {"dubins": DubinsCar, "isotropic": Isotropic, "double_integrator": DoubleIntegrator}
