"""The one safe-arithmetic evaluator: text parsed to an AST, checked against a whitelist, compiled to closures.

Three kinds of text are arithmetic in this project, and each is a :class:`Dialect` of this
module, with the same limits and the same named errors:

* numbers in configs (``"2*pi"``, :mod:`ttr_core.config.numbers`): constants only;
* state expressions on the env's step (``"atan2(obs[5], obs[4])"``,
  ``ttr_adapters.expressions``): names, subscripts, comparisons, numpy functions;
* CasADi dynamics (``"v*cos(theta)"``, ``ttr_plugins.models.expressions``): symbols and
  CasADi functions.

Nothing is passed to ``eval``. The shared rules:

* at most :data:`MAX_CHARS` characters (a dialect may allow fewer); a longer text, a syntax
  error or a text nested too deeply is refused naming the field;
* numbers, the constants ``pi``, ``e``, ``tau``, ``+ - * / **`` and unary ``- +``; the
  dialect adds names, functions (with their argument counts), comparisons and its own nodes;
* a subtree without names is computed once, when the text is compiled: a division by zero,
  a power beyond float range (checked before it is computed) or a result that is not a
  finite real number is refused then, as is a division by a constant zero anywhere.

Example:
    >>> NUMBER.compile("-pi/2")({}) == -math.pi / 2
    True
    >>> NUMBER.compile("1/0", "grid.lower[0]")({})
    Traceback (most recent call last):
    ...
    ttr_core.errors.ConfigError: grid.lower[0]: '1/0' divides by zero
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ttr_core.errors import ConfigError

MAX_CHARS = 2000
"""The longest text any dialect accepts (20,000 terms would exhaust Python's parser)."""

CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e, "tau": math.tau}
"""The named constants every dialect knows."""

VARIADIC = -2
"""The arity of a function taking two or more values (``argmin``; ``pick`` takes an index too)."""

Compiled = Callable[[Mapping[str, Any]], Any]
"""A compiled text: ``fn(scope) -> value``, the scope giving each free name's value."""

# (name, arguments, scope) -> its subtree compiled, or None where the dialect has no such node
Special = Callable[[ast.AST, Callable[[ast.AST], Compiled], Callable[[str], ConfigError]], "Compiled | None"]


def safe_power(base: Any, exponent: Any) -> Any:
    """``base ** exponent``; two numbers whose result is beyond float range raise ``OverflowError`` first."""
    if isinstance(base, float | int) and isinstance(exponent, float | int) and base != 0 \
            and exponent * math.log10(max(abs(base), 1e-300)) > 308:
        raise OverflowError
    return operator.pow(base, exponent)


# Python's operators serve numbers, numpy arrays and CasADi symbols alike
BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
          ast.Pow: safe_power}  # fmt: skip
UNARY = {ast.USub: operator.neg, ast.UAdd: operator.pos}
COMPARE = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge}


def _prefix(where: str | None) -> str:
    return f"{where}: " if where else ""


def parse(text: Any, where: str | None = None, max_chars: int = MAX_CHARS, too_long: str = "") -> ast.Expression:
    """``text`` parsed in ``eval`` mode, or one :class:`ConfigError` naming ``where``.

    Args:
        text: the expression (a number is read as its text).
        where: the config field named in errors, e.g. ``"state.components[2]"``.
        max_chars: the longest text accepted.
        too_long: advice appended when the text is too long.
    """
    if isinstance(text, bool) or not isinstance(text, str | int | float):
        raise ConfigError(f"{_prefix(where)}expected an expression string, got {str(text)[:80]!r}", field=where,
                          value=str(text)[:80])
    text = str(text)
    if len(text) > max_chars:
        raise ConfigError(f"{_prefix(where)}{text[:40]!r}... is {len(text):,} characters long; at most "
                          f"{max_chars:,}{too_long}", field=where, value=text[:80])
    try:
        return ast.parse(text.strip(), mode="eval")
    except (SyntaxError, RecursionError, MemoryError) as exc:
        raise ConfigError(f"{_prefix(where)}{text[:80]!r} is not a valid expression "
                          f"({getattr(exc, 'msg', 'nested too deeply')})", field=where, value=text) from None


@dataclass(frozen=True)
class Dialect:
    """What one kind of text may contain beyond the shared arithmetic, and how it is refused.

    Args:
        functions: name -> function a text may call.
        arity: name -> argument count (:data:`VARIADIC`: two or more values); by default a
            ufunc's ``nin``, else 1.
        free_names: whether names other than the constants are allowed (their values come
            from the scope); :meth:`compile` may narrow them to a given collection.
        comparisons: whether ``< <= > >=`` are allowed (for a ``where`` condition).
        special: compiles the dialect's own nodes (subscripts, attributes), or returns None.
        unfolded: functions never computed at compile time.
        grammar: the sentence a refusal ends with, saying what a text may contain.
        max_chars: the longest text accepted (at most :data:`MAX_CHARS`).
        too_long: advice appended when a text is too long.
    """

    functions: Mapping[str, Callable[..., Any]] = field(default_factory=dict)
    arity: Mapping[str, int] = field(default_factory=dict)
    free_names: bool = True
    comparisons: bool = False
    special: Special | None = None
    unfolded: frozenset[str] = frozenset()
    grammar: str = "use numbers, names, + - * / ** and the constants pi, e, tau"
    max_chars: int = MAX_CHARS
    too_long: str = ""

    def arguments(self, name: str) -> int:
        """How many arguments function ``name`` takes."""
        return self.arity.get(name, getattr(self.functions[name], "nin", 1))

    def parse(self, text: Any, where: str | None = None) -> ast.Expression:
        """:func:`parse` with this dialect's length limit."""
        return parse(text, where, self.max_chars, self.too_long)

    def compile(self, text: Any, where: str | None = None, names: Collection[str] | None = None) -> Compiled:
        """Check ``text`` against the dialect and compile it into ``fn(scope) -> value``.

        Args:
            text: the expression.
            where: the config field named in errors.
            names: the free names allowed (default: any, when the dialect has free names).

        Raises:
            ConfigError: on anything outside the dialect, or a constant part that divides by
                zero, overflows or is not a finite real number; naming ``where``.
        """
        source = str(text)
        return _Compiler(self, source, where, names).node(self.parse(text, where).body)

    def evaluate(self, text: Any, scope: Mapping[str, Any] | None = None, where: str | None = None) -> Any:
        """``text`` compiled and evaluated once on ``scope`` (only its names allowed).

        Raises:
            ConfigError: as :meth:`compile`, or when the evaluation itself fails (a division by
                zero at these values, a function given a value it cannot take).
        """
        scope = scope or {}
        compiled = self.compile(text, where, scope if self.free_names else None)
        try:
            return compiled(scope)
        except ZeroDivisionError:
            raise ConfigError(f"{_prefix(where)}{str(text)!r} divides by zero", field=where, value=text) from None
        except (OverflowError, RecursionError, MemoryError):
            raise ConfigError(f"{_prefix(where)}{str(text)!r} is too large a number", field=where,
                              value=text) from None
        except (TypeError, ValueError, NotImplementedError, RuntimeError) as exc:
            if isinstance(exc, ConfigError):
                raise
            raise ConfigError(f"{_prefix(where)}cannot evaluate {str(text)!r}: {exc}", field=where,
                              value=text) from None


class _Compiler:
    """Compiles one text's nodes under a dialect (one instance per :meth:`Dialect.compile`)."""

    def __init__(self, dialect: Dialect, text: str, where: str | None, names: Collection[str] | None) -> None:
        self.dialect, self.text, self.where, self.names = dialect, text, where, names

    def error(self, message: str) -> ConfigError:
        return ConfigError(f"{_prefix(self.where)}{message}", field=self.where, value=self.text)

    def refuse(self, what: str) -> ConfigError:
        return self.error(f"{what} is not allowed in {self.text!r}; {self.dialect.grammar}")

    def node(self, node: ast.AST) -> Compiled:
        folded = self.constant(node)
        if folded is not None:  # no names: computed once here, so 1/0 or 9**9**9 is refused before any use
            return lambda scope: folded
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.BinOp) and type(node.op) in BINARY:
            if isinstance(node.op, ast.Div) and self.constant(node.right) == 0:
                raise self.error(f"{self.text!r} divides by zero ({ast.unparse(node)!r}) whatever the names' values")
            op, left, right = BINARY[type(node.op)], self.node(node.left), self.node(node.right)
            return lambda scope: op(left(scope), right(scope))
        if isinstance(node, ast.UnaryOp) and type(node.op) in UNARY:
            op, operand = UNARY[type(node.op)], self.node(node.operand)
            return lambda scope: op(operand(scope))
        if (self.dialect.comparisons and isinstance(node, ast.Compare) and len(node.ops) == 1
                and type(node.ops[0]) in COMPARE):
            op, left, right = COMPARE[type(node.ops[0])], self.node(node.left), self.node(node.comparators[0])
            return lambda scope: op(left(scope), right(scope))
        if isinstance(node, ast.Call):
            fn, args = self.call(node), [self.node(a) for a in node.args]
            return lambda scope: fn(*(a(scope) for a in args))
        special = self.dialect.special(node, self.node, self.refuse) if self.dialect.special else None
        if special is not None:
            return special
        raise self.refuse(f"{type(node).__name__} ({ast.unparse(node)!r})")

    def name(self, name: str) -> Compiled:
        if name in CONSTANTS:
            value = CONSTANTS[name]
            return lambda scope: value
        if name in self.dialect.functions:
            raise self.refuse(f"the function {name!r} without a call")
        if not self.dialect.free_names:
            raise self.refuse(f"the name {name!r}")
        if self.names is not None and name not in self.names:
            allowed = ", ".join(sorted(self.names) + sorted(CONSTANTS))
            raise self.error(f"unknown name {name!r} in {self.text!r}; the names are {allowed}")
        return lambda scope: scope[name]

    def call(self, node: ast.Call) -> Callable[..., Any]:
        """The function of a call, after checking its name, keywords and argument count."""
        if not isinstance(node.func, ast.Name):
            raise self.refuse(f"Call ({ast.unparse(node)!r})")
        if node.func.id not in self.dialect.functions:
            raise self.refuse(f"the function {node.func.id!r}")
        name, count = node.func.id, len(node.args)
        if node.keywords:
            raise self.refuse(f"a keyword argument of {name}()")
        arity = self.dialect.arguments(name)
        least = 3 if name == "pick" else 2
        if any(isinstance(a, ast.Starred) for a in node.args) or (count < least if arity == VARIADIC else count != arity):
            takes = f"{least} or more arguments" if arity == VARIADIC else f"{arity} argument{'s' if arity > 1 else ''}"
            raise self.error(f"{name}() takes {takes}; {self.text!r} gives it {count}")
        return self.dialect.functions[name]

    def constant(self, node: ast.AST) -> float | None:
        """The value of a subtree that uses no names, or None.

        Raises:
            ConfigError: it divides by zero, overflows or is not a finite real number.
        """
        try:
            result = self._value(node)
        except ZeroDivisionError:
            raise self.error(f"{self.text!r} divides by zero") from None
        except (OverflowError, RecursionError):
            raise self.error(f"{self.text!r} is too large a number") from None
        if result is not None and (isinstance(result, complex) or not math.isfinite(result)):
            raise self.error(f"{self.text!r} is not a finite real number ({result})")
        return result

    def _value(self, n: ast.AST) -> float | None:
        if isinstance(n, ast.Constant) and isinstance(n.value, int | float) and not isinstance(n.value, bool):
            return float(n.value)
        if isinstance(n, ast.Name) and n.id in CONSTANTS:
            return CONSTANTS[n.id]
        if isinstance(n, ast.BinOp) and type(n.op) in BINARY:
            left, right = self._value(n.left), self._value(n.right)
            return None if left is None or right is None else BINARY[type(n.op)](left, right)
        if isinstance(n, ast.UnaryOp) and type(n.op) in UNARY:
            operand = self._value(n.operand)
            return None if operand is None else UNARY[type(n.op)](operand)
        if (isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id in self.dialect.functions
                and n.func.id not in self.dialect.unfolded and not n.keywords
                and len(n.args) == self.dialect.arguments(n.func.id)):
            args = [self._value(a) for a in n.args]
            if any(a is None for a in args):
                return None
            with np.errstate(all="ignore"):
                return float(self.dialect.functions[n.func.id](*args))
        return None


NUMBER = Dialect(free_names=False, max_chars=200,
                 grammar="it is not a number: write a literal or arithmetic on pi, e and tau with + - * / ** (e.g. '2*pi')")
"""Numbers in configs: constants and operators only."""
