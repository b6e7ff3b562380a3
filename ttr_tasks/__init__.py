"""The tasks: envs and their layouts, between the plugins (models, solvers, transforms) and the adapters.

* ``TTRPoint-v0``: a point robot to a disk (numpy only), the smallest goal-reaching task.
* ``TTRCar-v0``: the paper's car task in pybullet (docs/tasks/car.md).
* ``TTRPlanarQuad-v0``: the paper's planar quadrotor task in pybullet (docs/tasks/planar-quadrotor.md).
* ``batched_car``: the car task batched (:class:`~ttr_tasks.batched_car.BatchedCarEnv`).
* :class:`~ttr_tasks.multi_car.MultiCarEnv`: cars sharing an arena (PettingZoo).

The tasks reach the plugin registry through the ``ttr_register_tasks`` hook
(:mod:`ttr_tasks.builtin`), as a third-party task package's do, and gymnasium through
:func:`~ttr_tasks.registration.register_tasks`. Importing this package hands gymnasium the
built-in ones: ``gym.make("ttr_tasks:TTRCar-v0")`` imports it and then makes the env. pybullet is
imported only when a pybullet env is made. The pybullet helpers for a user's own robot are
:mod:`ttr_tasks.pybullet`.
"""

from __future__ import annotations

from ttr_core.lazy import lazy_exports
from ttr_tasks.builtin import TASKS
from ttr_tasks.registration import find_task, make_batched, register_tasks, register_with_gymnasium

_LAZY = {
    "BatchedCarEnv": "ttr_tasks.batched_car",
    "MultiCarEnv": "ttr_tasks.multi_car",
    "PointGoalEnv": "ttr_tasks.point",
}
__getattr__, __dir__, _LAZY_ALL = lazy_exports(__name__, _LAZY)
__all__ = [*_LAZY_ALL, "find_task", "make_batched", "register_tasks", "register_with_gymnasium"]

register_with_gymnasium(TASKS)  # the built-ins, for gym.make("ttr_tasks:TTRCar-v0"); the others: register_tasks()
