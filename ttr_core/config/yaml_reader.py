"""Reading config files: YAML with bounded cost, one clear error for every malformed file.

:func:`read_yaml` reads a file as UTF-8 YAML (YAML 1.2 floats: ``1e-3`` is a number) and
refuses, with one :class:`~ttr_core.errors.ConfigError` naming the file and the line:

* a file over :data:`MAX_BYTES`, or one that is not UTF-8;
* more than :data:`MAX_NODES` values once aliases are expanded (an alias bomb: nine levels
  of ten aliases each make 10**9 values from a few hundred bytes), a nesting deeper than
  :data:`MAX_DEPTH`, or an alias that contains itself;
* a mapping that repeats a key (YAML would keep the last one silently).

The checks walk the composed node graph once, counting each shared node's expanded size
only once, so their cost is linear in the file, before anything is built.
:func:`short_repr` renders a value for a message in bounded time, however large it is.
"""

from __future__ import annotations

import os
import re
import reprlib
from pathlib import Path

import yaml

from ttr_core.errors import ConfigError

MAX_BYTES = 10_000_000
"""The largest config file read (10 MB)."""
MAX_NODES = 1_000_000
"""The most values a config may hold, aliases expanded."""
MAX_DEPTH = 100
"""The deepest nesting of lists and mappings."""


class _Loader(yaml.SafeLoader):
    """YAML 1.1 with YAML 1.2's floats: ``1e-3`` and ``5E+2`` are numbers, not strings."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple, _REPR.maxset = 3, 8, 8, 8, 8
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 120, 120, 60


def short_repr(value: object, limit: int = 200) -> str:
    """``repr(value)`` bounded in size and time (nesting, lists and strings abbreviated), cut to ``limit``."""
    try:
        text = _REPR.repr(value)
    except (RecursionError, ValueError):  # a self-containing value; an int too long to print
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[:limit] + "..."


def _where(path: Path, node: yaml.Node) -> str:
    return f"config file {path}, line {node.start_mark.line + 1}"


def _check_nodes(root: yaml.Node, path: Path) -> None:
    """Refuse expansion beyond MAX_NODES, nesting beyond MAX_DEPTH, self-containing aliases and repeated keys."""
    sizes: dict[int, int] = {}  # id(node) -> expanded size, each shared node measured once
    open_nodes: set[int] = set()

    def size(node: yaml.Node, depth: int) -> int:
        key = id(node)
        if key in sizes:
            return sizes[key]
        if key in open_nodes:
            raise ConfigError(f"{_where(path, node)}: an alias refers to a value that contains it (a cycle); "
                              "write the value out", field="path", value=str(path))
        if depth > MAX_DEPTH:
            raise ConfigError(f"{_where(path, node)}: nested more than {MAX_DEPTH} levels deep; a config needs a few",
                              field="path", value=str(path))
        open_nodes.add(key)
        total = 1
        if isinstance(node, yaml.MappingNode):
            seen: dict[str, int] = {}
            for key_node, value_node in node.value:
                if isinstance(key_node, yaml.ScalarNode) and key_node.tag != "tag:yaml.org,2002:merge":
                    if key_node.value in seen:
                        raise ConfigError(
                            f"{_where(path, key_node)}: the key {key_node.value!r} appears twice in one mapping "
                            f"(first on line {seen[key_node.value]}); keep one", field=key_node.value,
                            value=str(path))
                    seen[key_node.value] = key_node.start_mark.line + 1
                total += size(key_node, depth + 1) + size(value_node, depth + 1)
        elif isinstance(node, yaml.SequenceNode):
            for item in node.value:
                total += size(item, depth + 1)
        if total > MAX_NODES:
            raise ConfigError(f"{_where(path, node)}: more than {MAX_NODES:,} values once its aliases are expanded "
                              "(an alias bomb?); a config holds a few hundred", field="path", value=str(path))
        open_nodes.discard(key)
        sizes[key] = total
        return total

    size(root, 0)


def read_yaml(source: str | os.PathLike) -> dict:
    """Read a YAML mapping from a file, with errors that name the file and line (see the module docstring).

    Raises:
        ConfigError: the file is missing, too large, not UTF-8, not YAML, not a mapping, or
            malformed as the module docstring lists.
    """
    path = Path(source)
    if not path.is_file():
        what = "does not exist" if not path.exists() else "is not a regular file"
        raise ConfigError(f"config file {str(path)!r} {what}", field="path", value=str(path))
    if path.stat().st_size > MAX_BYTES:
        raise ConfigError(f"config file {path} is {path.stat().st_size:,} bytes; a config is at most "
                          f"{MAX_BYTES:,}", field="path", value=str(path))
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config file {path} is not UTF-8 text (byte {exc.start}: {exc.object[exc.start:exc.start + 1]!r}); "
                          "save it as UTF-8", field="path", value=str(path)) from None
    try:
        loader = _Loader(text)
        loader.name = str(path)  # the marks name the file
        try:
            root = loader.get_single_node()
            if root is None:
                data = None
            else:
                _check_nodes(root, path)
                data = loader.construct_document(root)
        finally:
            loader.dispose()
    except yaml.YAMLError as exc:
        raise ConfigError(f"config file {path} is not valid YAML: {exc}", field="path", value=str(path)) from None
    except RecursionError:
        raise ConfigError(f"config file {path} is nested too deeply to read; a config needs a few levels",
                          field="path", value=str(path)) from None
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path} must hold a mapping; got {type(data).__name__}", value=short_repr(data))
    return data
