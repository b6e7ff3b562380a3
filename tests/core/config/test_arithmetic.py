"""The one safe-arithmetic evaluator: the config numbers, the state expressions and the CasADi
strings are dialects of it, with the same limits and the same named errors."""

from __future__ import annotations

import math

import pytest

from ttr_core.config.arithmetic import MAX_CHARS, NUMBER, Dialect, safe_power
from ttr_core.errors import ConfigError


def _dialects():
    """(name, compile text for field) for each dialect the project uses."""
    from ttr_adapters.expressions import STATE

    found = [("number", lambda text, field: NUMBER.compile(text, field)({})),
             ("state", lambda text, field: STATE.compile(text, field))]
    try:
        from ttr_plugins.models.expressions import parse_expression
    except ImportError:  # casadi is an extra
        return found
    import casadi as ca

    return found + [("casadi", lambda text, field: parse_expression(text, {"x": ca.SX.sym("x")}, field))]


DIALECTS = _dialects()


@pytest.mark.parametrize("text, message", [
    ("1/0", "divides by zero"),
    ("2 + 1/(3 - 3)", "divides by zero"),
    ("9**9**9", "too large a number"),
    ("2.0**10000", "too large a number"),
    ("1e999", "is not a finite real number"),
    ("(-8)**0.5", "is not a finite real number"),
    ("1 +", "is not a valid expression"),
    ("(" * 300 + "1" + ")" * 300, "is not a valid expression|characters long"),
    ("__import__('os')", "is not allowed"),
    ("(lambda: 1)()", "is not allowed"),
])  # fmt: skip
@pytest.mark.parametrize("dialect", [d for _, d in DIALECTS], ids=[n for n, _ in DIALECTS])
def test_every_dialect_refuses_the_same_text_with_the_same_named_error(dialect, text, message):
    """A hostile or broken constant text is one ConfigError naming the field, in every dialect, when it is read."""
    with pytest.raises(ConfigError, match=message) as info:
        dialect(text, "some.field")
    assert info.value.field == "some.field" and str(info.value).startswith("some.field: ")


@pytest.mark.parametrize("dialect", [d for _, d in DIALECTS], ids=[n for n, _ in DIALECTS])
def test_every_dialect_refuses_a_text_longer_than_its_limit(dialect):
    with pytest.raises(ConfigError, match="characters long; at most"):
        dialect("+".join(["1"] * MAX_CHARS), "some.field")


def test_a_division_by_a_constant_zero_is_refused_even_beside_names():
    """`x / (2 - 2)` divides by zero whatever x is: refused when compiled, not at the first use."""
    dialect = Dialect()
    with pytest.raises(ConfigError, match="divides by zero"):
        dialect.compile("x / (2 - 2)", "f")
    assert dialect.compile("x / (2 - 1)", "f")({"x": 3.0}) == 3.0


def test_names_and_functions_are_checked_against_the_dialect():
    dialect = Dialect(functions={"cos": math.cos})
    assert dialect.evaluate("cos(x) * tau", {"x": 0.0}) == pytest.approx(math.tau)
    with pytest.raises(ConfigError, match="unknown name 'y'.*the names are x, e, pi, tau"):
        dialect.evaluate("cos(y)", {"x": 0.0}, "f")
    with pytest.raises(ConfigError, match=r"cos\(\) takes 1 argument; 'cos\(x, x\)' gives it 2"):
        dialect.compile("cos(x, x)", "f")
    with pytest.raises(ConfigError, match="the function 'sin' is not allowed"):
        dialect.compile("sin(x)", "f")
    with pytest.raises(ConfigError, match="the name 'x' is not allowed.*not a number"):
        NUMBER.evaluate("x + 1", where="grid.lower[0]")
    with pytest.raises(ConfigError, match="Compare"):  # comparisons are the state dialect's
        dialect.compile("x < 1", "f")


def test_the_power_guard_refuses_overflow_before_computing_it():
    assert safe_power(2.0, 10.0) == 1024.0 and safe_power(0.0, 1e6) == 0.0 and safe_power(10.0, -400.0) == 0.0
    with pytest.raises(OverflowError):
        safe_power(10.0, 309.0)
