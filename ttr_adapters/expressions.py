"""State expressions: s~ written as arithmetic on the observation, never passed to ``eval``.

A config can compute each TTR state component from the env's step::

    state:
      source: expression
      define: {heading: "atan2(observation[5], observation[4])"}
      components: ["100*observation[0]", "100*observation[1]", "heading"]

The text is parsed with :mod:`ast` and compiled node by node into closures over numpy,
after checking every node against a whitelist (the approach of the CasADi model's
:mod:`ttr_plugins.models.expressions`). The names an expression may use:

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
import operator
from collections.abc import Callable
from typing import Any

import numpy as np

from ttr_adapters.step_scope import Scope, read_attribute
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

VARIADIC = -2
"""The arity of ``argmin`` (two or more values) and ``pick`` (an index and two or more values)."""

#: How many arguments each function takes (:data:`VARIADIC`: at least two values).
ARITY: dict[str, int] = ({name: getattr(fn, "nin", 1) for name, fn in FUNCTIONS.items()}
                         | {"clip": 3, "where": 3, "argmin": VARIADIC, "pick": VARIADIC})

#: Named constants an expression may use.
CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e, "tau": math.tau}

#: Names that always exist in an expression's scope.
STEP_NAMES = ("obs", "info", "env")

# Python's operators serve numbers and numpy arrays alike, and cost far less than ufunc calls on scalars
_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
           ast.Pow: operator.pow}  # fmt: skip
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}
# comparisons (for where's condition): element-wise on arrays, booleans on numbers
_COMPARE = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge}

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
    """Check ``text`` against the whitelist and compile it into ``fn(scope) -> value``.

    Args:
        text: the expression, Python syntax, e.g. ``"atan2(observation[5], observation[4])"``.
        field: the config field named in errors, e.g. ``"state.components[2]"``.

    Raises:
        ConfigError: on a syntax error or any construct outside the whitelist, naming ``field``.
    """
    return _compile(_parse(text, field).body, text, field)


MAX_CHARS = 2000
"""The longest expression (a state component is a few dozen characters; 20,000 terms would exhaust the parser)."""


def _parse(text: Any, field: str) -> ast.Expression:
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ConfigError(f"{field}: expected an expression string, got {str(text)[:80]!r}", field=field,
                          value=str(text)[:80])
    if len(str(text)) > MAX_CHARS:
        raise ConfigError(f"{field}: the expression is {len(str(text)):,} characters long; at most {MAX_CHARS:,} "
                          "(name parts of it in state.define)", field=field, value=str(text)[:80])
    try:
        return ast.parse(str(text).strip(), mode="eval")
    except (SyntaxError, RecursionError, MemoryError) as exc:
        raise ConfigError(f"{field}: {str(text)[:80]!r} is not a valid expression ({getattr(exc, 'msg', 'nested too deeply')})",
                          field=field, value=text) from None


def _compile(node: ast.AST, text: str, field: str) -> Compiled:
    def refuse(what: str) -> ConfigError:
        return ConfigError(
            f"{field}: {what} is not allowed in {text!r}; expressions use numbers, names, [index] or ['key'], "
            f".attribute on env, + - * / **, < <= > >= and the functions {', '.join(sorted(FUNCTIONS))}",
            field=field, value=text,
        )  # fmt: skip

    def sub(child: ast.AST) -> Compiled:
        return _compile(child, text, field)

    folded = _constant(node, text, field)
    if folded is not None:  # no names: computed once here, so 1/0 or 9**9**9 is refused before any step
        return lambda scope: folded
    if isinstance(node, ast.Name):
        name = node.id
        if name in CONSTANTS:
            value = CONSTANTS[name]
            return lambda scope: value
        if name in FUNCTIONS:
            raise refuse(f"the function {name!r} without a call")
        return lambda scope: scope[name]
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        if isinstance(node.op, ast.Div) and _constant(node.right, text, field) == 0:
            raise ConfigError(f"{field}: {text!r} divides by zero ({ast.unparse(node)!r}) at every step",
                              field=field, value=text)
        op, left, right = _BINARY[type(node.op)], sub(node.left), sub(node.right)
        return lambda scope: op(left(scope), right(scope))
    if isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _COMPARE:
        op, left, right = _COMPARE[type(node.ops[0])], sub(node.left), sub(node.comparators[0])
        return lambda scope: op(left(scope), right(scope))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        op, operand = _UNARY[type(node.op)], sub(node.operand)
        return lambda scope: op(operand(scope))
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
        if node.func.id not in FUNCTIONS:
            raise refuse(f"the function {node.func.id!r}")
        _check_arity(node, text, field)
        fn, args = FUNCTIONS[node.func.id], [sub(a) for a in node.args]
        return lambda scope: fn(*(a(scope) for a in args))
    if isinstance(node, ast.Subscript):
        return _subscript(node, sub(node.value), refuse)
    if isinstance(node, ast.Attribute) and not node.attr.startswith("_") and _rooted_at_env(node):
        base, attr = sub(node.value), node.attr
        return lambda scope: read_attribute(base(scope), attr)
    raise refuse(f"{type(node).__name__} ({ast.unparse(node)!r})")


def _check_arity(node: ast.Call, text: str, field: str) -> None:
    """A call's argument count against :data:`ARITY`.

    Raises:
        ConfigError: naming the function, what it takes and what ``text`` gives it.
    """
    name, count, arity = node.func.id, len(node.args), ARITY[node.func.id]
    least = 3 if name == "pick" else 2
    if any(isinstance(a, ast.Starred) for a in node.args) or (count < least if arity == VARIADIC else count != arity):
        takes = f"{least} or more arguments" if arity == VARIADIC else f"{arity} argument{'s' if arity > 1 else ''}"
        raise ConfigError(f"{field}: {name}() takes {takes}; {text!r} gives it {count}", field=field, value=text)


def _constant(node: ast.AST, text: str, field: str) -> float | None:
    """The value of a subtree that uses no names (numbers, constants, operators, calls on those), or None.

    Raises:
        ConfigError: it divides by zero, overflows or is not a finite number (``1e999``).
    """
    def value(n: ast.AST) -> float | None:
        if isinstance(n, ast.Constant) and isinstance(n.value, (int, float)) and not isinstance(n.value, bool):
            return float(n.value)
        if isinstance(n, ast.Name) and n.id in CONSTANTS:
            return CONSTANTS[n.id]
        if isinstance(n, ast.BinOp) and type(n.op) in _BINARY:
            left, right = value(n.left), value(n.right)
            if left is None or right is None:
                return None
            if isinstance(n.op, ast.Pow) and left != 0 and right * math.log10(max(abs(left), 1e-300)) > 308:
                raise OverflowError
            return _BINARY[type(n.op)](left, right)
        if isinstance(n, ast.UnaryOp) and type(n.op) in _UNARY:
            operand = value(n.operand)
            return None if operand is None else _UNARY[type(n.op)](operand)
        if (isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in FUNCTIONS and not n.keywords
                and len(n.args) == ARITY[n.func.id] and n.func.id != "where"):
            args = [value(a) for a in n.args]
            if any(a is None for a in args):
                return None
            with np.errstate(all="ignore"):
                return float(FUNCTIONS[n.func.id](*args))
        return None

    try:
        result = value(node)
    except ZeroDivisionError:
        raise ConfigError(f"{field}: {text!r} divides by zero", field=field, value=text) from None
    except (OverflowError, RecursionError):
        raise ConfigError(f"{field}: {text!r} is too large a number", field=field, value=text) from None
    if result is not None and (isinstance(result, complex) or not math.isfinite(result)):
        raise ConfigError(f"{field}: {text!r} is not a finite number ({result}); every step would read it",
                          field=field, value=text)
    return result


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
