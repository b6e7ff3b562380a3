"""Optional dependencies: which extra installs which package, and one clear error when it is missing.

Example:
    >>> require("math").pi > 3
    True
    >>> extra_for("matplotlib")
    'plot'
"""

from __future__ import annotations

import importlib
from types import ModuleType

from ttr_core.errors import TTRError

EXTRAS = {
    "matplotlib": "plot", "pybullet": "pybullet", "pybullet_utils": "pybullet", "torch": "torch",
    "casadi": "casadi", "gymnasium": "gym", "stable_baselines3": "sb3", "sb3_contrib": "sb3", "rsl_rl": "rsl",
    "tensordict": "rsl", "pettingzoo": "pettingzoo", "hj_reachability": "bench", "jax": "bench", "ray": "ray",
}  # fmt: skip
"""Top-level package -> the ``ttr-shaping`` extra that installs it (pyproject.toml)."""


class MissingDependencyError(TTRError, ImportError):
    """An optional package is not installed; the message names the extra that installs it."""


def extra_for(module: str) -> str | None:
    """The extra that installs the top-level package of ``module``, or None."""
    return EXTRAS.get(module.split(".")[0])


def install_hint(module: str) -> str:
    """``pip install "ttr-shaping[<extra>]"`` for ``module`` (or ``pip install <module>``)."""
    extra = extra_for(module)
    return f'pip install "ttr-shaping[{extra}]"' if extra else f"pip install {module.split('.')[0]}"


def require(module: str, purpose: str = "") -> ModuleType:
    """Import ``module``, or raise :class:`MissingDependencyError` saying what to install.

    Args:
        module: the module to import, e.g. ``"matplotlib.pyplot"``.
        purpose: what needs it, for the message, e.g. ``"plotting a TTR"``.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        if exc.name is not None and exc.name.split(".")[0] != module.split(".")[0]:
            raise  # the package is there but broken inside: not a missing extra
        purpose = f" (for {purpose})" if purpose else ""
        raise MissingDependencyError(f"the optional package {module.split('.')[0]!r}{purpose} is not installed: "
                                     f"{install_hint(module)}") from None


def headless_pyplot(purpose: str = "") -> ModuleType:
    """matplotlib's ``pyplot`` on its file-only ``Agg`` backend (figures are written, never shown), or
    :class:`MissingDependencyError` saying what to install."""
    require("matplotlib", purpose).use("Agg")
    return importlib.import_module("matplotlib.pyplot")
