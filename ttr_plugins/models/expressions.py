"""Safe parsing of dynamics written as strings, e.g. ``"v*cos(theta)"``, into CasADi SX.

The string is the :data:`DYNAMICS` dialect of the core's one safe-arithmetic evaluator
(:mod:`ttr_core.config.arithmetic`): only numbers, the declared symbol names, the constants
``pi``, ``e``, ``tau``, ``+ - * / **`` and the whitelisted math functions below are accepted,
with the core's limits. Nothing is ever passed to ``eval``. Anything else raises
:class:`~ttr_core.errors.ConfigError` naming the field and the offending token.

Example:
    >>> import casadi as ca
    >>> theta = ca.SX.sym("theta")
    >>> str(parse_expression("2*cos(theta)", {"theta": theta}))
    '(2.*cos(theta))'
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as ca

from ttr_core.config.arithmetic import Dialect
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

#: Argument counts of the functions that take two (the rest take one).
ARITY: dict[str, int] = {name: 2 for name in ("atan2", "fmin", "fmax", "min", "max", "pow")}

#: CasADi dynamics as a dialect of the core's one safe-arithmetic evaluator.
DYNAMICS = Dialect(
    functions=FUNCTIONS, arity=ARITY,
    grammar=f"use numbers, + - * / **, the declared names, the constants pi, e, tau and the functions "
            f"{', '.join(sorted(FUNCTIONS))}",
)  # fmt: skip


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
    return ca.SX(DYNAMICS.evaluate(text, symbols, field))
