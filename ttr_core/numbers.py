"""Numbers in configs: a literal, or arithmetic on ``pi``, ``e`` and ``tau`` (``"2*pi"``, ``"-pi/4"``).

Nothing else is evaluated: the string is parsed to an AST and walked over numbers, the three
constants and ``+ - * / **``; a result beyond float range, a division by zero or a string over
:data:`MAX_EXPRESSION_CHARS` is refused with a ``ValueError`` naming it (the config layer turns
it into a :class:`~ttr_core.errors.ConfigError` naming the field).

Example:
    >>> parse_number("-pi/2") == -math.pi / 2, numbers_in({"lower": ["-pi", 1], "name": "dubins"})
    (True, {'lower': [-3.141592653589793, 1], 'name': 'dubins'})
"""

from __future__ import annotations

import ast
import math
import operator
import re
from typing import Any

_CONSTANTS = {"pi": math.pi, "e": math.e, "tau": math.tau}
_BINOPS = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv, ast.Pow: operator.pow}
_UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}
MAX_EXPRESSION_CHARS = 200
"""The longest arithmetic string a numeric field accepts."""


def _power(base: float, exponent: float) -> float:
    """``base ** exponent``, refusing a result beyond float range before computing it (a tiny one is 0)."""
    if base != 0 and exponent * math.log10(max(abs(base), 1e-300)) > 308:
        raise OverflowError
    return operator.pow(base, exponent)


_BINOPS[ast.Pow] = _power


def parse_number(value: Any) -> Any:
    """Evaluate a numeric literal or an arithmetic string over ``pi``, ``e``, ``tau``.

    Example:
        >>> parse_number("-pi/2") == -math.pi / 2
        True
    """
    if not isinstance(value, str):
        return value

    def walk(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _CONSTANTS:
            return _CONSTANTS[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
            return _BINOPS[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](walk(node.operand))
        raise ValueError(
            f"{value!r} is not a number; write a number or arithmetic on pi, e and tau (e.g. '2*pi')"
        )

    if len(value) > MAX_EXPRESSION_CHARS:
        raise ValueError(f"{value[:40]!r}... is {len(value):,} characters long; a number is at most "
                         f"{MAX_EXPRESSION_CHARS}")
    try:
        result = walk(ast.parse(value.strip(), mode="eval"))
    except SyntaxError as exc:
        raise ValueError(f"{value!r} is not a number: {exc.msg}") from None
    except ZeroDivisionError:
        raise ValueError(f"{value!r} divides by zero") from None
    except (OverflowError, RecursionError, MemoryError):
        raise ValueError(f"{value!r} is too large a number") from None
    if isinstance(result, complex) or not math.isfinite(result):
        raise ValueError(f"{value!r} is not a finite real number")
    return result


_ARITHMETIC = re.compile(r"^[\s\d.+\-*/()eE]*(?:(?:pi|tau)[\s\d.+\-*/()eE]*)*$")


def numbers_in(value: Any) -> Any:
    """``value`` with arithmetic strings (``"-pi/4"``, ``"2*pi"``, ``"1e-3"``) read as numbers, in lists too."""
    if isinstance(value, str) and any(c.isdigit() for c in value) and _ARITHMETIC.match(value):
        return parse_number(value)
    if isinstance(value, str) and value.strip() in ("pi", "tau", "-pi", "-tau"):
        return parse_number(value)
    if isinstance(value, (list, tuple)):
        return type(value)(numbers_in(v) for v in value)
    if isinstance(value, dict):
        return {k: numbers_in(v) for k, v in value.items()}
    return value


def flat(value: Any) -> list:
    """The scalars of a scalar, a list or a tuple (nested)."""
    if isinstance(value, (list, tuple)):
        return [x for v in value for x in flat(v)]
    return [value]
