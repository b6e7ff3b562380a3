"""The built-in tasks, as a plugin of the ``ttr`` entry-point group (as a third-party task package's are).

Importing this module imports no env: the records name them by path, and
:func:`ttr_tasks.registration.register_tasks` hands them to gymnasium.
"""

from __future__ import annotations

from ttr_core import hookimpl
from ttr_core.plugins.task import Task

TASKS: dict[str, Task] = {
    "TTRPoint-v0": Task("ttr_tasks.point:PointGoalEnv", max_episode_steps=60,
                        description="a point robot to a disk (numpy only)"),
    "TTRCar-v0": Task("ttr_tasks.car:TTRCarEnv", max_episode_steps=400,
                      description="the paper's car task in pybullet (docs/tasks/car.md)"),
    "TTRPlanarQuad-v0": Task("ttr_tasks.quadrotor:TTRPlanarQuadEnv", max_episode_steps=300,
                             description="the paper's planar quadrotor in pybullet (docs/tasks/planar-quadrotor.md)"),
    # float64: as the experiment grids before 0.4 (the env's float32 default would change a resumed grid's physics)
    "batched_car": Task(vector_entry_point="ttr_tasks.batched_car:BatchedCarEnv", kwargs={"dtype": "float64"},
                        description="the car task batched in numba or torch, num_envs at once (docs/tasks/car.md)"),
}  # fmt: skip
"""The built-in tasks by env id."""


@hookimpl
def ttr_register_tasks() -> dict[str, Task]:
    return dict(TASKS)
