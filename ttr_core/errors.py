"""Domain exceptions. Each carries the offending value and says how to fix it.

All inherit from :class:`TTRError`, and from the builtin that fits (``ValueError``,
``KeyError``, ...), so ``except ValueError`` keeps working for callers that expect it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class TTRError(Exception):
    """Base class of every error raised by ttr-shaping."""


class InvalidGridError(TTRError, ValueError):
    """A grid specification is malformed (too few points, empty bounds, ...)."""


class StateShapeError(TTRError, ValueError):
    """A state array has the wrong shape for the grid or model it is evaluated on."""


class ConfigError(TTRError, ValueError):
    """A configuration file or mapping failed validation.

    Attributes:
        field: dotted path of the offending field, e.g. ``"grid.shape.0"``.
        value: the value that was rejected.
    """

    def __init__(self, message: str, field: str | None = None, value: object = None) -> None:
        super().__init__(message)
        self.field = field
        self.value = value


class PluginError(TTRError):
    """Base class of registry errors."""


class UnknownPluginError(PluginError, KeyError):
    """A plugin name was looked up that no registered plugin provides."""

    def __init__(self, kind: str, name: str, available: Iterable[str]) -> None:
        self.kind, self.name = kind, name
        self.available = sorted(available)
        close = difflib.get_close_matches(name, self.available, n=1)
        hint = f" Did you mean {close[0]!r}?" if close else ""
        message = (
            f"unknown {kind} {name!r}.{hint} Available {kind}s: "
            f"{', '.join(self.available) or '(none)'}. Run `ttr plugins` to list every plugin."
        )
        super().__init__(message)

    def __str__(self) -> str:  # KeyError would otherwise repr() the message
        return str(self.args[0])


class UnavailablePluginError(UnknownPluginError):
    """A known plugin that cannot load here (a missing optional dependency); the message says what to install."""

    def __init__(self, kind: str, name: str, hint: str) -> None:
        self.kind, self.name, self.hint, self.available = kind, name, hint, []
        KeyError.__init__(self, f"{kind} {name!r} needs an optional dependency that is not installed: {hint}. "
                                "`ttr plugins` lists what is available.")


class DuplicatePluginError(PluginError, ValueError):
    """Two plugins register the same name for the same kind."""


class PluginLoadError(PluginError, ImportError):
    """A plugin from the ``ttr`` entry-point group failed to import or register.

    Attributes:
        plugin: the entry-point name of the plugin.
    """

    def __init__(self, message: str, plugin: str) -> None:
        super().__init__(message)
        self.plugin = plugin


class CacheError(TTRError, ValueError):
    """A cached or saved TTR artifact is corrupted, truncated or inconsistent."""


class SolverError(TTRError, ValueError):
    """Solver settings or inputs are invalid."""


class NotConvergedWarning(UserWarning):
    """A solver stopped at its iteration cap before reaching its tolerance."""


class PluginWarning(UserWarning):
    """A third-party plugin was skipped (it failed to import, register or answer a hook, or
    it repeats a name); set ``TTR_STRICT_PLUGINS=1`` to make it an error."""


class ConfigWarning(UserWarning):
    """A config that validates but looks wrong at run time (an ``info`` key that never appears)."""


class ProblemError(ConfigError, SolverError):
    """The problem's parts do not fit together (a goal with no grid point, obstacles that
    cover it, a model that is not finite on the grid); ``field`` names the config section."""


class SettingsError(ConfigError, SolverError):
    """A solver setting is of the wrong type or value; ``field`` is ``solver.settings.<name>``."""

