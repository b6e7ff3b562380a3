"""A task a plugin provides: an env by import path, with what gymnasium needs to register it.

The core keeps these records and never imports the env (``ttr_tasks.register_tasks`` does,
when an env is made). A task is either a gymnasium env (``entry_point``) or a batched env
that steps ``num_envs`` copies at once (``vector_entry_point``), or both.

Example:
    >>> task = Task("my_pkg.envs:MyRobotEnv", max_episode_steps=500, kwargs={"layout": "open"})
    >>> task.module, task.batched
    ('my_pkg.envs', False)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from ttr_core.errors import ConfigError

_ENTRY_POINT = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")


@dataclass(frozen=True)
class Task:
    """An env a config can name.

    Args:
        entry_point: ``"module:Class"`` of a gymnasium env, or None for a batched-only task.
        max_episode_steps: the time limit gymnasium adds (None: the env's own).
        kwargs: defaults passed to the env (a config's ``kwargs`` override them).
        vector_entry_point: ``"module:Class"`` of a batched env taking ``num_envs``.
        description: one line for ``ttr plugins``.
    """

    entry_point: str | None = None
    max_episode_steps: int | None = None
    kwargs: dict[str, Any] = field(default_factory=dict)
    vector_entry_point: str | None = None
    description: str = ""

    def __post_init__(self) -> None:
        if self.entry_point is None and self.vector_entry_point is None:
            raise ConfigError("a Task needs an entry_point or a vector_entry_point ('module:Class')",
                              field="entry_point", value=None)
        for name in ("entry_point", "vector_entry_point"):
            value = getattr(self, name)
            if value is not None and not _ENTRY_POINT.match(value):
                raise ConfigError(f"Task.{name} {value!r} is not 'module:Class' (e.g. 'my_pkg.envs:MyRobotEnv')",
                                  field=name, value=value)

    @property
    def batched(self) -> bool:
        """True when the task has a batched env (``num_envs`` copies in one object)."""
        return self.vector_entry_point is not None

    @property
    def module(self) -> str:
        """The module that defines the env (the gymnasium one when there are both)."""
        return (self.entry_point or self.vector_entry_point or "").split(":")[0]
