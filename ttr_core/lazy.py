"""Lazy public names for a package: import the module that defines a name on first access (PEP 562).

Example (a package's ``__init__.py``)::

    from ttr_core.lazy import lazy_exports

    __getattr__, __dir__, __all__ = lazy_exports(__name__, {"DubinsCar": "ttr_plugins.models.dubins"})
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(package: str, table: dict[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]], list[str]]:
    """``(__getattr__, __dir__, __all__)`` for ``package``, whose names ``table`` maps to their modules."""
    names = sorted(table)

    def __getattr__(name: str) -> Any:  # noqa: N807 (the module hook's name)
        if name in table:
            return getattr(importlib.import_module(table[name]), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__() -> list[str]:  # noqa: N807
        return names

    return __getattr__, __dir__, names
