"""Every registered task (built-in or from a task package's ``ttr_register_tasks`` hook) handed to gymnasium.

gymnasium 1.x reads no entry points of its own, so the tasks reach its registry here:
:mod:`ttr_tasks`'s import hands gymnasium the built-in tasks (without building the plugin
registry, which imports ``ttr_tasks.builtin`` itself), and the adapters and the experiment
runner call :func:`register_tasks`, every registered task, before they make an env, so ``gym.make("TTRCar-v0")`` and a
config's ``env: MyRobot-v0`` work without importing the package that defines it.

Example:
    >>> import gymnasium as gym
    >>> register_tasks()["TTRPoint-v0"].max_episode_steps
    60
    >>> gym.make("TTRPoint-v0").spec.max_episode_steps
    60
"""

from __future__ import annotations

from typing import Any

from ttr_core.errors import ConfigError
from ttr_core.plugins.registry import get_registry
from ttr_core.plugins.task import Task

_REGISTERED: dict[str, Task] = {}  # what this process gave gymnasium


def register_tasks() -> dict[str, Task]:
    """Register every task of the plugin registry with gymnasium (once each); returns them by id."""
    tasks = get_registry().tasks
    register_with_gymnasium(tasks)
    return tasks


def register_with_gymnasium(tasks: dict[str, Task]) -> None:
    """Hand ``tasks`` to gymnasium's registry, each once (an id gymnasium has from elsewhere is left
    alone); nothing without gymnasium (a core-only install still loads the task records)."""
    try:
        import gymnasium as gym
    except ImportError:
        return
    for name, task in tasks.items():
        if _REGISTERED.get(name) == task:
            continue
        if name not in gym.registry or name in _REGISTERED:
            gym.register(id=name, entry_point=task.entry_point, vector_entry_point=task.vector_entry_point,
                         max_episode_steps=task.max_episode_steps, kwargs=dict(task.kwargs))
        _REGISTERED[name] = task


def find_task(name: str) -> Task | None:
    """The registered task ``name`` (``"ttr_tasks:TTRCar-v0"`` or ``"TTRCar-v0"``), or None for an env
    that is gymnasium's alone (``"CartPole-v1"``)."""
    return register_tasks().get(name.rsplit(":", 1)[-1])


def load_entry_point(path: str) -> Any:
    """The class (or function) that ``"module:Class"`` names."""
    import importlib

    module, _, attr = path.partition(":")
    return getattr(importlib.import_module(module), attr)


def make_batched(name: str, num_envs: int, **kwargs: Any) -> Any:
    """The batched env of task ``name``: ``num_envs`` copies in one object, the task's kwargs under ``kwargs``.

    Raises:
        ConfigError: no registered task has that name, or it has no batched env.
    """
    task = find_task(name)
    if task is None or not task.batched:
        batched = sorted(n for n, t in register_tasks().items() if t.batched)
        raise ConfigError(f"env {name!r} is not a batched task; the batched tasks are {batched}", field="env",
                          value=name)
    return load_entry_point(task.vector_entry_point)(num_envs=num_envs, **{**task.kwargs, **kwargs})
