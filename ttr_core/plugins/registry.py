"""The name -> class registry built from the plugin manager (:mod:`~ttr_core.plugins.loading`).

Built-ins are read first, so a third-party plugin cannot shadow them; a plugin's entries
are taken all or none, so a bad plugin leaves nothing half-registered. Models, solvers and
transforms are classes; tasks are :class:`~ttr_core.plugins.task.Task` records.
"""

from __future__ import annotations

import inspect
import logging
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import pluggy

from ttr_core.config.schema import TTRConfig
from ttr_core.errors import (
    DuplicatePluginError,
    PluginError,
    PluginLoadError,
    UnavailablePluginError,
    UnknownPluginError,
)
from ttr_core.plugins import hookspecs
from ttr_core.plugins.loading import (  # noqa: F401  (STRICT_ENV, strict_plugins: re-exported, their old home)
    DISABLE_AUTOLOAD_ENV,
    STRICT_ENV,
    _fail,
    builtin_plugins,
    get_plugin_manager,
    plugin_distributions,
    strict_plugins,
)
from ttr_core.plugins.task import Task
from ttr_core.problem.dynamics import Dynamics
from ttr_core.runtime.transform import RewardTransform
from ttr_core.solve.solver import Solver

logger = logging.getLogger(__name__)

_ENV_ID = re.compile(r"^(?:[A-Za-z_][\w.-]*/)?[A-Za-z_][\w.-]*$")

BASES: dict[str, type] = {"model": Dynamics, "solver": Solver, "transform": RewardTransform, "task": Task}
"""What every registered entry of a kind must be: a subclass (models may also be factories), or a
:class:`Task` instance for tasks."""


@dataclass(frozen=True)
class PluginEntry:
    """One registered class (or model factory) and where it came from."""

    name: str
    cls: Any
    plugin: str
    distribution: str


def _check_entry(kind: str, name: Any, cls: Any) -> str | None:
    """Why ``name -> cls`` is not a valid entry of ``kind``, or None."""
    if kind == "task":  # an env id, as gymnasium spells them ("MyRobot-v0", "my_ns/MyRobot-v1")
        if not isinstance(name, str) or not _ENV_ID.match(name):
            return f"the task name {name!r} is not an env id such as 'MyRobot-v0'"
        return None if isinstance(cls, Task) else f"{name!r} -> {cls!r} is not a {Task.__module__}.Task"
    if not isinstance(name, str) or not name.isidentifier():
        return f"the name {name!r} is not an identifier"
    base = BASES[kind]
    if isinstance(cls, type):
        if not issubclass(cls, base):
            return f"{name!r} -> {cls.__qualname__} is not a subclass of {base.__module__}.{base.__qualname__}"
        if inspect.isabstract(cls):
            missing = sorted(getattr(cls, "__abstractmethods__", ()))
            return f"{name!r} -> {cls.__qualname__} is abstract (it does not implement {', '.join(missing)})"
        return None
    if kind == "model" and callable(cls):
        return None
    return f"{name!r} -> {cls!r} is not a {base.__qualname__} subclass"


class Registry:
    """Name lookup over every registered model, solver and transform.

    Built-ins are read first, so a third-party plugin cannot shadow them.

    Example:
        >>> registry = get_registry()
        >>> registry.model("dubins").__name__
        'DubinsCar'
    """

    def __init__(self, pm: pluggy.PluginManager) -> None:
        self.pm = pm
        self.distributions = plugin_distributions(pm)
        self.entries: dict[str, dict[str, PluginEntry]] = {kind: {} for kind in hookspecs.HOOK_KINDS.values()}
        self.config_schemas: list[type] = []
        self.unavailable: dict[str, dict[str, str]] = {kind: {} for kind in self.entries}
        """Plugins that cannot load here: ``{kind: {name: what to install}}`` (``ttr_unavailable_plugins``)."""
        for plugin_name, plugin in self._plugins_builtins_first():
            self._read_plugin(plugin_name, plugin)
        logger.info("plugins: %s", {kind: sorted(table) for kind, table in self.entries.items()})

    def _plugins_builtins_first(self) -> list[tuple[str, object]]:
        plugins = self.pm.list_name_plugin()
        builtins = builtin_plugins()
        return sorted(plugins, key=lambda item: (item[0] not in builtins,
                                                 builtins.index(item[0]) if item[0] in builtins else 0))

    def _call(self, hook_name: str, plugin: object) -> list:
        """Call ``hook_name`` through pluggy on ``plugin`` alone."""
        others = [p for _, p in self.pm.list_name_plugin() if p is not plugin]
        return self.pm.subset_hook_caller(hook_name, remove_plugins=others)()

    def _read_plugin(self, plugin_name: str, plugin: object) -> None:
        """Collect one plugin's entries, all or none, so a bad plugin leaves nothing half-registered."""
        dist, builtin = self.distributions.get(plugin_name, "?"), plugin_name in builtin_plugins()
        found: dict[str, dict[str, PluginEntry]] = {kind: {} for kind in self.entries}
        schemas: list[type] = []
        try:
            for hook_name, kind in hookspecs.HOOK_KINDS.items():
                for provided in self._call(hook_name, plugin):
                    if not isinstance(provided, dict):
                        raise PluginLoadError(
                            f"plugin {plugin_name!r} ({dist}): hook {hook_name}() must return a dict of name -> "
                            f"class; got {type(provided).__name__}", plugin=plugin_name)
                    for name, cls in provided.items():
                        problem = _check_entry(kind, name, cls)
                        if problem:
                            raise PluginLoadError(f"plugin {plugin_name!r} ({dist}): {hook_name}(): {problem}",
                                                  plugin=plugin_name)
                        if name in self.entries[kind]:
                            other = self.entries[kind][name]
                            raise DuplicatePluginError(
                                f"{kind} name {name!r} is registered twice: by plugin {other.plugin!r} "
                                f"({other.distribution}) and by plugin {plugin_name!r} ({dist}). Rename one of "
                                "them or uninstall one distribution.")
                        found[kind][name] = PluginEntry(name, cls, plugin_name, dist)
            unavailable: dict[str, dict[str, str]] = {}
            for provided in self._call("ttr_unavailable_plugins", plugin):
                for kind, names in dict(provided).items():
                    unavailable.setdefault(kind, {}).update({str(n): str(h) for n, h in dict(names).items()})
            for schema in self._call("ttr_config_schema", plugin):
                if not (isinstance(schema, type) and issubclass(schema, TTRConfig)):
                    raise PluginLoadError(f"plugin {plugin_name!r} ({dist}): ttr_config_schema() must return a "
                                          f"subclass of TTRConfig; got {schema!r}", plugin=plugin_name)
                if schema.model_config.get("extra") != "forbid":  # it would let every config's typos through
                    raise PluginLoadError(f"plugin {plugin_name!r} ({dist}): ttr_config_schema() returned "
                                          f"{schema.__qualname__} with extra={schema.model_config.get('extra')!r}; "
                                          "config schemas must keep extra='forbid'", plugin=plugin_name)
                schemas.append(schema)
        except PluginError as exc:
            _fail(exc, builtin)
            return
        except (Exception, SystemExit) as exc:  # a hook that raises: name the plugin
            _fail(PluginLoadError(f"plugin {plugin_name!r} ({dist}): a hook raised {type(exc).__name__}: {exc}",
                                  plugin=plugin_name), builtin)
            return
        for kind, table in found.items():
            self.entries[kind].update(table)
        for kind, names in unavailable.items():
            if kind in self.unavailable:
                self.unavailable[kind].update({n: h for n, h in names.items() if n not in self.entries[kind]})
        self.config_schemas.extend(schemas)

    def get(self, kind: str, name: str) -> Any:
        """The class registered as ``name`` for ``kind`` (model, solver, transform)."""
        table = self.entries[kind]
        if name not in table:
            hint = self.unavailable.get(kind, {}).get(name)
            if hint is not None:
                raise UnavailablePluginError(kind, name, hint)
            raise UnknownPluginError(kind, name, table)
        return table[name].cls

    def model(self, name: str) -> Any:
        """The model class (or factory) registered as ``name``."""
        return self.get("model", name)

    def solver(self, name: str) -> type:
        """The solver class registered as ``name``."""
        return self.get("solver", name)

    def transform(self, name: str) -> type:
        """The reward-transform class registered as ``name``."""
        return self.get("transform", name)

    def task(self, name: str) -> Task:
        """The task registered as ``name`` (an env id, e.g. ``"TTRCar-v0"``)."""
        return self.get("task", name)

    @property
    def tasks(self) -> dict[str, Task]:
        """Every registered task by name, built-ins first."""
        return {name: entry.cls for name, entry in self.entries["task"].items()}

    def config_schema(self) -> type:
        """The config schema: :class:`TTRConfig` extended by every plugin's ``ttr_config_schema``."""
        schemas = list(dict.fromkeys(self.config_schemas))
        if not schemas:
            return TTRConfig
        if len(schemas) == 1:
            return schemas[0]
        return _combined_schema(tuple(schemas))


@lru_cache(maxsize=8)
def _combined_schema(schemas: tuple[type, ...]) -> type:
    return type("CombinedTTRConfig", schemas, {"__doc__": "TTRConfig with the sections of every plugin."})


@lru_cache(maxsize=1)
def _default_registry(autoload_env: str, strict_env: str) -> Registry:
    return Registry(get_plugin_manager())


def get_registry() -> Registry:
    """The process-wide registry, built on first use (rebuilt if the autoload or strict switch changes)."""
    return _default_registry(os.environ.get(DISABLE_AUTOLOAD_ENV, ""), os.environ.get(STRICT_ENV, ""))


def clear_registry_cache() -> None:
    """Forget the process-wide registry, e.g. after installing a plugin."""
    _default_registry.cache_clear()
