"""The plugin manager and the name -> class registry built from it.

Loading order, as in pytest and pluggy's eggsample host:

1. add the hookspecs of :mod:`ttr_core.plugins.hookspecs`;
2. register the built-in plugins: the entry points of the ``ttr`` group that ttr-shaping
   itself declares (``pyproject.toml``), loaded as a third-party package's are, even when
   autoloading is off, with ``check_pending()``, so a misspelt hook name fails loudly. The
   core names no module of the layers above it;
3. load the other entry points of the ``ttr`` group through pluggy's
   ``load_setuptools_entrypoints``, one entry point at a time, unless
   ``TTR_DISABLE_PLUGIN_AUTOLOAD`` is set. pluggy records each plugin's distribution
   (``list_plugin_distributions()``), and the registry reads it from there.

A third-party plugin that fails (an import error, an invalid hook, a hook that raises or
returns something other than ``{name: class}``, a name that is already taken) is skipped
with one :class:`~ttr_core.errors.PluginWarning` naming the plugin and its distribution,
so the built-ins and the other plugins stay usable; with ``TTR_STRICT_PLUGINS=1`` it is
an error instead. A failing built-in is always an error.

Nothing happens at import time: call :func:`get_plugin_manager` or :func:`get_registry`.
"""

from __future__ import annotations

import inspect
import logging
import os
import warnings
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata as importlib_metadata
from typing import Any

import pluggy

from ttr_core._version import __version__
from ttr_core.config.schema import TTRConfig
from ttr_core.errors import (
    DuplicatePluginError,
    PluginError,
    PluginLoadError,
    PluginWarning,
    UnavailablePluginError,
    UnknownPluginError,
)
from ttr_core.plugins import hookspecs
from ttr_core.problem.dynamics import Dynamics
from ttr_core.runtime.transform import RewardTransform
from ttr_core.solve.solver import Solver

logger = logging.getLogger(__name__)

DISTRIBUTION = "ttr-shaping"
BUILTIN_DISTRIBUTION = f"{DISTRIBUTION} {__version__}"
DISABLE_AUTOLOAD_ENV = "TTR_DISABLE_PLUGIN_AUTOLOAD"
STRICT_ENV = "TTR_STRICT_PLUGINS"
BASES: dict[str, type] = {"model": Dynamics, "solver": Solver, "transform": RewardTransform}
"""The class every registered entry of a kind must derive from (models may also be factories)."""


def strict_plugins() -> bool:
    """True when ``TTR_STRICT_PLUGINS`` is set: a failing third-party plugin is an error."""
    return os.environ.get(STRICT_ENV, "").lower() not in ("", "0", "false", "no")


def _fail(error: PluginError, builtin: bool) -> None:
    """Raise ``error`` for built-ins and in strict mode; else warn that the plugin is skipped."""
    if builtin or strict_plugins():
        raise error
    warnings.warn(f"{str(error).rstrip('.')}. The plugin is skipped; set {STRICT_ENV}=1 to make this an error.",
                  PluginWarning, stacklevel=4)


def _is_builtin(ep: Any) -> bool:
    return ep.dist is not None and ep.dist.name == DISTRIBUTION


@lru_cache(maxsize=1)
def builtin_plugins() -> tuple[str, ...]:
    """The names of the built-in plugins: the ``ttr`` entry points ttr-shaping declares.

    Raises:
        PluginLoadError: the package's metadata declares none (it is not installed).
    """
    names = tuple(ep.name for ep in importlib_metadata.entry_points(group=hookspecs.ENTRY_POINT_GROUP)
                  if _is_builtin(ep))
    if not names:
        raise PluginLoadError(f"{DISTRIBUTION} declares its built-in plugins as entry points of the "
                              f"{hookspecs.ENTRY_POINT_GROUP!r} group, and none is installed: install the package "
                              "(pip install -e . in a checkout) rather than importing it from a bare source tree",
                              plugin=DISTRIBUTION)
    return names


def _load_entry_points(pm: pluggy.PluginManager) -> None:
    group = hookspecs.ENTRY_POINT_GROUP
    for ep in importlib_metadata.entry_points(group=group):
        if _is_builtin(ep) or pm.has_plugin(ep.name):
            continue
        dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist else "unknown distribution"
        try:
            pm.load_setuptools_entrypoints(group, name=ep.name)
            pm.check_pending()
        except (Exception, SystemExit) as exc:  # any failure is the plugin's, even sys.exit() at import: say whose
            if pm.has_plugin(ep.name):
                pm.unregister(name=ep.name)
            _fail(PluginLoadError(
                f"plugin {ep.name!r} from {dist} (entry point {ep.value!r} in group {group!r}) failed to "
                f"load: {type(exc).__name__}: {exc}. Fix or uninstall that distribution, or set "
                f"{DISABLE_AUTOLOAD_ENV}=1 to skip third-party plugins.", plugin=ep.name), builtin=False)


def get_plugin_manager(autoload: bool | None = None) -> pluggy.PluginManager:
    """Build a fresh plugin manager with built-in and installed plugins.

    Args:
        autoload: load the ``ttr`` entry-point group; default: unless
            ``TTR_DISABLE_PLUGIN_AUTOLOAD`` is set to a non-empty value.
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    pm.add_hookspecs(hookspecs)
    builtins = set(builtin_plugins())
    for ep in importlib_metadata.entry_points(group=hookspecs.ENTRY_POINT_GROUP):
        if ep.name not in builtins or pm.has_plugin(ep.name):
            continue
        try:
            pm.register(ep.load(), name=ep.name)
        except pluggy.PluginValidationError as exc:
            raise PluginLoadError(f"built-in plugin {ep.name!r} is invalid: {exc}", plugin=ep.name) from exc
    pm.check_pending()
    if autoload is None:
        autoload = not os.environ.get(DISABLE_AUTOLOAD_ENV)
    if autoload:
        _load_entry_points(pm)
    return pm


def plugin_distributions(pm: pluggy.PluginManager) -> dict[str, str]:
    """``{plugin name: "distribution version"}`` as pluggy recorded them; built-ins are ours."""
    found = {pm.get_name(plugin): f"{dist.metadata['Name']} {dist.version}"
             for plugin, dist in pm.list_plugin_distributions()}
    return {name: found.get(name, BUILTIN_DISTRIBUTION) for name, _ in pm.list_name_plugin()}


@dataclass(frozen=True)
class PluginEntry:
    """One registered class (or model factory) and where it came from."""

    name: str
    cls: Any
    plugin: str
    distribution: str


def _check_entry(kind: str, name: Any, cls: Any) -> str | None:
    """Why ``name -> cls`` is not a valid entry of ``kind``, or None."""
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
