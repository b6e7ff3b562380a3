"""mkdocs hook: ``<!-- api: package -->`` in a page becomes one mkdocstrings block per public name.

The packages export their public API through ``__all__``, some lazily (PEP 562
``__getattr__``, :mod:`ttr_core.lazy`), which a static reader cannot follow. So the
reference pages name each public class and function at the module that defines it, read
from the package itself when the site is built; other public names (constants, markers)
are listed with their value's type.
"""

from __future__ import annotations

import importlib
import inspect
import re

MARKER = re.compile(r"<!-- api: ([\w.]+) -->")


def _blocks(package: str) -> str:
    module = importlib.import_module(package)
    lazy = getattr(module, "_LAZY", {})
    documented, others = [], []
    for name in module.__all__:
        where = lazy.get(name)
        if where is None:
            obj = getattr(module, name)
            if not (inspect.isclass(obj) or inspect.isfunction(obj)):
                others.append(f"- `{name}`: {type(obj).__name__}")
                continue
            where = obj.__module__
        documented.append(f"::: {where}.{name}\n    options:\n      heading_level: 2\n")
    text = "\n".join(documented)
    if others:
        text += "\n## Other public names\n\n" + "\n".join(others) + "\n"
    return text


def on_page_markdown(markdown, page, config, files):  # noqa: ANN001, ANN201
    return MARKER.sub(lambda match: _blocks(match.group(1)), markdown)
