"""Numbers in configs: a literal, or arithmetic on ``pi``, ``e`` and ``tau`` (``"2*pi"``, ``"-pi/4"``).

Nothing else is evaluated: the string is the :data:`~ttr_core.config.arithmetic.NUMBER` dialect of the
one safe-arithmetic evaluator (:mod:`ttr_core.config.arithmetic`), numbers, the three constants and
``+ - * / **``; a result beyond float range, a division by zero or a string over
:data:`MAX_EXPRESSION_CHARS` is refused with a ``ValueError`` naming it (the config layer names
the field).

Example:
    >>> import math
    >>> parse_number("-pi/2") == -math.pi / 2, numbers_in({"lower": ["-pi", 1], "name": "dubins"})
    (True, {'lower': [-3.141592653589793, 1], 'name': 'dubins'})
"""

from __future__ import annotations

import re
from typing import Any

from ttr_core.config.arithmetic import NUMBER

MAX_EXPRESSION_CHARS = NUMBER.max_chars
"""The longest arithmetic string a numeric field accepts."""


def parse_number(value: Any) -> Any:
    """Evaluate a numeric literal or an arithmetic string over ``pi``, ``e``, ``tau`` (:data:`NUMBER`).

    Raises:
        ConfigError: (a ``ValueError``) naming what is wrong with the text.

    Example:
        >>> parse_number("2*tau") == 4 * parse_number("pi")
        True
    """
    return NUMBER.evaluate(value) if isinstance(value, str) else value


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
