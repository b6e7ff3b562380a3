"""The plugin manager and the name -> class registry built from it.

Loading order, as in pytest and pluggy's eggsample host:

1. add the hookspecs of :mod:`ttr_core.hookspecs`;
2. load the ``ttr`` entry-point group, unless ``TTR_DISABLE_PLUGIN_AUTOLOAD`` is set;
3. register the built-in plugins of :data:`BUILTIN_PLUGINS` through the same
   :func:`register_plugin` call;
4. ``check_pending()``, so a misspelled hook name fails loudly.

Nothing happens at import time: call :func:`get_plugin_manager` or
:func:`get_registry`.
"""

from __future__ import annotations

import importlib
import os
from dataclasses import dataclass
from functools import lru_cache
from importlib import metadata as importlib_metadata

import pluggy

from ttr_core import hookspecs
from ttr_core.errors import DuplicatePluginError, PluginLoadError, UnknownPluginError

BUILTIN_PLUGINS: tuple[str, ...] = (
    "ttr_plugins.models", "ttr_plugins.solvers", "ttr_plugins.transforms", "ttr_experiments.cli",
)
"""Modules registered as plugins on every plugin manager."""

DISABLE_AUTOLOAD_ENV = "TTR_DISABLE_PLUGIN_AUTOLOAD"


def register_plugin(pm: pluggy.PluginManager, plugin: object, name: str, distribution: str) -> None:
    """Register one plugin object, recording the distribution that provides it.

    Raises:
        PluginLoadError: the plugin's hooks do not match the hookspecs.
    """
    try:
        pm.register(plugin, name=name)
    except pluggy.PluginValidationError as exc:
        raise PluginLoadError(f"plugin {name!r} (from {distribution}) is invalid: {exc}", plugin=name) from exc
    pm.ttr_distributions[name] = distribution  # type: ignore[attr-defined]


def _load_entry_points(pm: pluggy.PluginManager) -> None:
    for ep in importlib_metadata.entry_points(group=hookspecs.ENTRY_POINT_GROUP):
        dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist else "unknown distribution"
        if ep.value.split(":")[0] in BUILTIN_PLUGINS or pm.has_plugin(ep.name):
            continue
        try:
            plugin = ep.load()
        except Exception as exc:  # any import failure is the plugin's, say so
            raise PluginLoadError(
                f"plugin {ep.name!r} from {dist} (entry point {ep.value!r} in group "
                f"{hookspecs.ENTRY_POINT_GROUP!r}) failed to import: {type(exc).__name__}: {exc}. "
                f"Fix or uninstall that distribution, or set {DISABLE_AUTOLOAD_ENV}=1 to skip "
                "third-party plugins.",
                plugin=ep.name,
            ) from exc
        register_plugin(pm, plugin, ep.name, dist)


def get_plugin_manager(autoload: bool | None = None) -> pluggy.PluginManager:
    """Build a fresh plugin manager with built-in and installed plugins.

    Args:
        autoload: load the ``ttr`` entry-point group; default: unless
            ``TTR_DISABLE_PLUGIN_AUTOLOAD`` is set to a non-empty value.
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    pm.ttr_distributions = {}  # type: ignore[attr-defined]
    pm.add_hookspecs(hookspecs)
    if autoload is None:
        autoload = not os.environ.get(DISABLE_AUTOLOAD_ENV)
    if autoload:
        _load_entry_points(pm)
    from ttr_core._version import __version__

    for modname in BUILTIN_PLUGINS:
        register_plugin(pm, importlib.import_module(modname), modname, f"ttr-shaping {__version__}")
    pm.check_pending()
    return pm


@dataclass(frozen=True)
class PluginEntry:
    """One registered class and where it came from."""

    name: str
    cls: type
    plugin: str
    distribution: str


class Registry:
    """Name lookup over every registered model, solver and transform.

    Example:
        >>> registry = get_registry()
        >>> registry.model("dubins").__name__
        'DubinsCar'
    """

    def __init__(self, pm: pluggy.PluginManager) -> None:
        self.pm = pm
        self.entries: dict[str, dict[str, PluginEntry]] = {kind: {} for kind in hookspecs.HOOK_KINDS.values()}
        for hook_name, kind in hookspecs.HOOK_KINDS.items():
            for impl in getattr(pm.hook, hook_name).get_hookimpls():
                provided = impl.function() or {}
                if not isinstance(provided, dict):
                    raise PluginLoadError(
                        f"plugin {impl.plugin_name!r}: hook {hook_name}() must return a dict of "
                        f"name -> class; got {type(provided).__name__}",
                        plugin=impl.plugin_name,
                    )
                for name, cls in provided.items():
                    if name in self.entries[kind]:
                        other = self.entries[kind][name]
                        raise DuplicatePluginError(
                            f"{kind} name {name!r} is registered twice: by plugin {other.plugin!r} "
                            f"({other.distribution}) and by plugin {impl.plugin_name!r} "
                            f"({pm.ttr_distributions.get(impl.plugin_name, '?')}). Rename one of them "
                            "or uninstall one distribution."
                        )
                    self.entries[kind][name] = PluginEntry(
                        name, cls, impl.plugin_name, pm.ttr_distributions.get(impl.plugin_name, "?")
                    )

    def get(self, kind: str, name: str) -> type:
        """The class registered as ``name`` for ``kind`` (model, solver, transform)."""
        table = self.entries[kind]
        if name not in table:
            raise UnknownPluginError(kind, name, table)
        return table[name].cls

    def model(self, name: str) -> type:
        """The model class registered as ``name``."""
        return self.get("model", name)

    def solver(self, name: str) -> type:
        """The solver class registered as ``name``."""
        return self.get("solver", name)

    def transform(self, name: str) -> type:
        """The reward-transform class registered as ``name``."""
        return self.get("transform", name)


@lru_cache(maxsize=1)
def _default_registry(autoload_env: str) -> Registry:
    return Registry(get_plugin_manager())


def get_registry() -> Registry:
    """The process-wide registry, built on first use (rebuilt if the autoload switch changes)."""
    return _default_registry(os.environ.get(DISABLE_AUTOLOAD_ENV, ""))


def clear_registry_cache() -> None:
    """Forget the process-wide registry, e.g. after installing a plugin."""
    _default_registry.cache_clear()
