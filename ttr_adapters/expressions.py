"""State expressions: s~ written as arithmetic on the observation, never passed to ``eval``.

A config can compute each TTR state component from the env's step::

    state:
      source: expression
      define: {heading: "atan2(observation[5], observation[4])"}
      components: ["100*observation[0]", "100*observation[1]", "heading"]

The text is the :data:`STATE` dialect of the core's one safe-arithmetic evaluator
(:mod:`ttr_core.config.arithmetic`, which the config numbers and the CasADi model's strings use too):
parsed with :mod:`ast`, every node checked against a whitelist and compiled into closures
over numpy. The names an expression may use:

* ``obs``: the whole observation; for a ``Dict`` observation each key is also a name
  (``observation``, ``achieved_goal``, ``desired_goal``);
* ``info``: the step's info dict, read by key (``info["is_success"]``);
* ``env``: attributes of ``env.unwrapped`` (``env.state[0]``);
* the names in ``define`` (evaluated in order, each may use the earlier ones);
* the constants ``pi``, ``e``, ``tau`` and the functions in :data:`FUNCTIONS`, with the
  comparisons ``<``, ``<=``, ``>``, ``>=`` for ``where(condition, a, b)``, and ``argmin`` /
  ``pick`` to select: the x offset to the nearer of two landmarks is
  ``pick(argmin(hypot(obs[4], obs[5]), hypot(obs[6], obs[7])), obs[4], obs[6])``.

A division by a constant zero is refused when the config loads, as is a constant
expression that overflows.

An integer subscript indexes the last axis, so one expression serves one env (an
observation ``(k,)``) and a vector of envs (``(N, k)``) alike; values are read as float64.

Example:
    >>> import numpy as np
    >>> fn = compile_expression("100 * (observation[0] - desired_goal[0])", "state.components[0]")
    >>> float(fn({"observation": np.array([0.5, 0.0]), "desired_goal": np.array([0.25, 0.0])}))
    25.0
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.step_scope import Scope, read_attribute
from ttr_core.config.arithmetic import CONSTANTS, VARIADIC, Dialect
from ttr_core.errors import ConfigError


def wrap_angle(angle: Any) -> Any:
    """``angle`` wrapped into ``[-pi, pi)``."""
    return np.mod(np.add(angle, math.pi), 2 * math.pi) - math.pi


def argmin(*values: Any) -> Any:
    """The position (0, 1, ...) of the smallest of ``values``, element-wise (the first on ties)."""
    return np.argmin(np.stack(np.broadcast_arrays(*values)), axis=0)


def pick(index: Any, *values: Any) -> Any:
    """``values[index]``, element-wise: ``pick(argmin(d0, d1), x0, x1)`` is the ``x`` of the nearer one."""
    stacked = np.stack(np.broadcast_arrays(*values))
    index = np.clip(np.asarray(index).astype(np.int64), 0, len(values) - 1)
    return np.take_along_axis(stacked, np.broadcast_to(index, stacked.shape[1:])[None], axis=0)[0]


#: Functions an expression may call, by name (elementwise over numpy arrays).
FUNCTIONS: dict[str, Callable[..., Any]] = {
    "sin": np.sin, "cos": np.cos, "tan": np.tan, "asin": np.arcsin, "acos": np.arccos, "atan": np.arctan,
    "atan2": np.arctan2, "hypot": np.hypot, "sqrt": np.sqrt, "exp": np.exp, "log": np.log, "abs": np.abs,
    "sign": np.sign, "floor": np.floor, "ceil": np.ceil, "min": np.minimum, "max": np.maximum, "clip": np.clip,
    "wrap_angle": wrap_angle, "where": np.where, "argmin": argmin, "pick": pick,
}  # fmt: skip

#: How many arguments each function takes (:data:`~ttr_core.config.arithmetic.VARIADIC`: at least two values).
ARITY: dict[str, int] = ({name: getattr(fn, "nin", 1) for name, fn in FUNCTIONS.items()}
                         | {"clip": 3, "where": 3, "argmin": VARIADIC, "pick": VARIADIC})

#: Names that always exist in an expression's scope.
STEP_NAMES = ("obs", "info", "env")

Compiled = Callable[[Scope], Any]


def names_in(text: str, field: str) -> set[str]:
    """The free names (not functions or constants) that ``text`` uses."""
    tree = _parse(text, field)
    return {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and n.id not in CONSTANTS and n.id not in FUNCTIONS}


def _integer_index(index: ast.AST) -> int | None:
    """The integer of a subscript ``[i]`` or ``[-i]``, else None."""
    sign = 1
    if isinstance(index, ast.UnaryOp) and isinstance(index.op, ast.USub):
        index, sign = index.operand, -1
    return sign * index.value if isinstance(index, ast.Constant) and type(index.value) is int else None


def positions_in(text: str, field: str) -> list[tuple[str, int]]:
    """Every ``name[i]`` with an integer ``i`` (negative too) in ``text``: ``[(name, i), ...]``."""
    found = []
    for node in ast.walk(_parse(text, field)):
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name):
            position = _integer_index(node.slice)
            if position is not None:
                found.append((node.value.id, position))
    return found


def obs_positions(texts: list[str]) -> list[int] | None:
    """The positions ``[i, j, ...]`` when every text is a plain ``obs[i]`` (negative ``i`` too), else None:
    such a state is an index of the observation, read without evaluating expressions."""
    positions = []
    for k, text in enumerate(texts):
        node = _parse(text, f"state.components[{k}]").body
        plain = isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == "obs"
        position = _integer_index(node.slice) if plain else None
        if position is None:
            return None
        positions.append(position)
    return positions or None


def compile_expression(text: str, field: str) -> Compiled:
    """Check ``text`` against the whitelist (:data:`STATE`) and compile it into ``fn(scope) -> value``.

    Args:
        text: the expression, Python syntax, e.g. ``"atan2(observation[5], observation[4])"``.
        field: the config field named in errors, e.g. ``"state.components[2]"``.

    Raises:
        ConfigError: on a syntax error or any construct outside the whitelist, naming ``field``.
    """
    return STATE.compile(text, field)


def _parse(text: Any, field: str) -> ast.Expression:
    return STATE.parse(text, field)


def _special(node: ast.AST, sub: Callable[[ast.AST], Compiled], refuse: Callable[[str], ConfigError]) -> Compiled | None:
    """The state dialect's own nodes: ``name[i]``, ``info['key']`` and ``env.attribute``."""
    if isinstance(node, ast.Subscript):
        return _subscript(node, sub(node.value), refuse)
    if isinstance(node, ast.Attribute) and not node.attr.startswith("_") and _rooted_at_env(node):
        base, attr = sub(node.value), node.attr
        return lambda scope: read_attribute(base(scope), attr)
    return None


def _subscript(node: ast.Subscript, base: Compiled, refuse: Callable[[str], ConfigError]) -> Compiled:
    index, position = node.slice, _integer_index(node.slice)
    if isinstance(index, ast.Constant) and isinstance(index.value, str):
        key = index.value
        return lambda scope: base(scope)[key]
    if position is not None:

        def element(scope: Scope) -> Any:  # the last axis (one env or N envs), in float64 whatever the env's dtype
            value = base(scope)
            if type(value) is not np.ndarray or value.dtype != np.float64:
                value = np.asarray(value, dtype=np.float64)
            # one env: a numpy scalar, whose arithmetic is ten times cheaper than a 0-d array's (same bits)
            return value[position] if value.ndim == 1 else value[..., position]

        return element
    raise refuse(f"the subscript [{ast.unparse(node.slice)}] (use an integer or a 'key')")


def _rooted_at_env(node: ast.AST) -> bool:
    while isinstance(node, ast.Attribute):
        node = node.value
    return isinstance(node, ast.Name) and node.id == "env"


#: State expressions as a dialect of the core's one safe-arithmetic evaluator.
STATE = Dialect(
    functions=FUNCTIONS, arity=ARITY, comparisons=True, special=_special, unfolded=frozenset({"where"}),
    grammar=f"expressions use numbers, names, [index] or ['key'], .attribute on env, + - * / **, < <= > >= and "
            f"the functions {', '.join(sorted(FUNCTIONS))}",
    too_long=" (name parts of it in state.define)",
)  # fmt: skip
