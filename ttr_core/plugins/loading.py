"""The plugin manager: the ``ttr`` hook specifications and the plugins of the ``ttr`` entry-point group.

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

Nothing happens at import time: call :func:`get_plugin_manager`, or
:func:`~ttr_core.plugins.registry.get_registry` for the name lookup built from it.
"""

from __future__ import annotations

import logging
import os
import warnings
from functools import lru_cache
from importlib import metadata as importlib_metadata
from typing import Any

import pluggy

from ttr_core._version import __version__
from ttr_core.errors import PluginError, PluginLoadError, PluginWarning
from ttr_core.plugins import hookspecs

logger = logging.getLogger(__name__)

DISTRIBUTION = "ttr-shaping"
BUILTIN_DISTRIBUTION = f"{DISTRIBUTION} {__version__}"
DISABLE_AUTOLOAD_ENV = "TTR_DISABLE_PLUGIN_AUTOLOAD"
STRICT_ENV = "TTR_STRICT_PLUGINS"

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
