"""Safe parsing of dynamics written as strings, e.g. ``"v*cos(theta)"``, into CasADi SX.

The string is parsed with :mod:`ast` and walked node by node: only numbers,
the declared symbol and constant names, ``+ - * / **`` and the whitelisted math
functions below are accepted. Nothing is ever passed to ``eval``. Anything else
raises :class:`~ttr_core.errors.ConfigError` naming the offending token.

Example:
    >>> import casadi as ca
    >>> theta = ca.SX.sym("theta")
    >>> str(parse_expression("2*cos(theta)", {"theta": theta}))
    '(2.*cos(theta))'
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable
from typing import Any

import casadi as ca

from ttr_core.errors import ConfigError

#: Math functions an expression may call, by name.
FUNCTIONS: dict[str, Callable[..., Any]] = {
    "sin": ca.sin, "cos": ca.cos, "tan": ca.tan,
    "asin": ca.asin, "acos": ca.acos, "atan": ca.atan, "atan2": ca.atan2,
    "sinh": ca.sinh, "cosh": ca.cosh, "tanh": ca.tanh,
    "exp": ca.exp, "log": ca.log, "sqrt": ca.sqrt, "abs": ca.fabs, "fabs": ca.fabs,
    "sign": ca.sign, "fmin": ca.fmin, "fmax": ca.fmax, "min": ca.fmin, "max": ca.fmax,
    "pow": ca.power, "floor": ca.floor, "ceil": ca.ceil,
}  # fmt: skip

#: Named constants an expression may use.
CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e}

def _power(base: Any, exponent: Any) -> Any:
    """``base ** exponent``; two numbers whose result is beyond float range are refused before computing it."""
    if isinstance(base, float) and isinstance(exponent, float) and base != 0 \
            and exponent * math.log10(max(abs(base), 1e-300)) > 308:
        raise OverflowError
    return base**exponent


_BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
           ast.Div: lambda a, b: a / b, ast.Pow: _power}  # fmt: skip
MAX_CHARS = 2000
"""The longest expression (as for state expressions, ``ttr_adapters.expressions``)."""
_UNARY = {ast.USub: lambda a: -a, ast.UAdd: lambda a: a}


def parse_expression(text: str, symbols: dict[str, Any], field: str = "f") -> ca.SX:
    """Parse ``text`` into a CasADi expression over ``symbols``.

    Args:
        text: the expression, Python syntax, e.g. ``"-0.0025*cos(3*position)"``.
        symbols: name -> SX symbol or number (states, controls, user constants).
        field: config field named in errors, e.g. ``"model.params.f[1]"``.

    Raises:
        ConfigError: on a syntax error or any name, operator or construct outside the whitelist.
    """
    if not isinstance(text, str):
        raise ConfigError(f"{field}: expected an expression string, got {str(text)[:80]!r}", field=field,
                          value=str(text)[:80])
    if len(text) > MAX_CHARS:
        raise ConfigError(f"{field}: the expression is {len(text):,} characters long; at most {MAX_CHARS:,}",
                          field=field, value=text[:80])
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ConfigError(
            f"{field}: cannot parse {text!r} (syntax error at column {exc.offset}); write Python-style "
            "arithmetic such as 'v*cos(theta)'",
            field=field,
            value=text,
        ) from None

    def bad(node: ast.AST, what: str) -> ConfigError:
        token = ast.get_source_segment(text.strip(), node) or type(node).__name__
        allowed = ", ".join(sorted(symbols) + sorted(CONSTANTS))
        return ConfigError(
            f"{field}: {what} {token!r} in {text!r} is not allowed; use numbers, + - * / **, "
            f"the names {allowed} and the functions {', '.join(sorted(FUNCTIONS))}",
            field=field,
            value=text,
        )

    def walk(node: ast.AST) -> Any:
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in symbols:
                return symbols[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            raise bad(node, "unknown name")
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](walk(node.operand))
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                raise bad(node.func, "unknown function")
            if node.keywords:
                raise bad(node, "keyword arguments in")
            return FUNCTIONS[node.func.id](*(walk(a) for a in node.args))
        raise bad(node, "construct")

    try:
        return ca.SX(walk(tree))
    except ZeroDivisionError:
        raise ConfigError(f"{field}: {text!r} divides by zero", field=field, value=text) from None
    except (OverflowError, RecursionError, MemoryError):
        raise ConfigError(f"{field}: {text!r} is too large a number (or nested too deeply)", field=field,
                          value=text) from None
    except (TypeError, NotImplementedError, RuntimeError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(f"{field}: cannot evaluate {text!r}: {exc}", field=field, value=text) from None
