"""A formula's one-step version in plain Python: the selections of :mod:`ttr_core.elementwise` written out.

A transform formula runs once per env step in the single-env wrapper, where each call of
:func:`~ttr_core.elementwise.where` or :func:`~ttr_core.elementwise.minimum` (a type test,
then the selection) costs more than the arithmetic itself. :func:`scalar_formula` compiles
the formula's own source a second time with those calls replaced by Python's conditional
expression (``where(c, a, b)`` becomes ``(a if c else b)``, ``not_(c)`` becomes
``(not c)``, ``minimum(a, b)`` a two-argument compare) and with each helper formula it
calls replaced by that helper's scalar version. The definition stays one function; the
scalar version is derived from it, and ``tests/core/test_scalar_formula.py`` checks both
give the same bits on random steps.

Example:
    >>> from ttr_core.elementwise import minimum, where
    >>> def clipped(x, bound):
    ...     return where(x > 0.0, minimum(x, bound), 0.0)
    >>> fast = scalar_formula(clipped)
    >>> fast(3.0, 2.0), fast(-1.0, 2.0)
    (2.0, 0.0)
"""

from __future__ import annotations

import ast
import inspect
import textwrap
from collections.abc import Callable
from types import FunctionType
from typing import Any

_SCALAR: dict[Callable, Callable] = {}  # formula -> its scalar version


def scalar_minimum(a: float, b: float) -> float:
    """:func:`~ttr_core.elementwise.minimum` of two numbers (NaN stays NaN)."""
    return b if a > b else a


class _Inline(ast.NodeTransformer):
    def __init__(self, names: dict[str, Any]) -> None:
        self.names = names
        self.helpers: dict[str, FunctionType] = {}

    def visit_Call(self, node: ast.Call) -> ast.AST:
        self.generic_visit(node)
        target = self.names.get(node.func.id) if isinstance(node.func, ast.Name) else None
        name = getattr(target, "__name__", None)
        module = getattr(target, "__module__", "")
        if module == "ttr_core.elementwise" and name == "where" and len(node.args) == 3:
            return ast.IfExp(test=node.args[0], body=node.args[1], orelse=node.args[2])
        if module == "ttr_core.elementwise" and name == "not_" and len(node.args) == 1:
            return ast.UnaryOp(op=ast.Not(), operand=node.args[0])
        if module == "ttr_core.elementwise" and name == "minimum":
            node.func = ast.Name(id="_scalar_minimum", ctx=ast.Load())
        elif isinstance(target, FunctionType) and module.startswith("ttr_") and module != "ttr_core.elementwise":
            self.helpers[node.func.id] = target  # a helper formula: its scalar version
            node.func = ast.Name(id=f"_scalar_{node.func.id}", ctx=ast.Load())
        return node


def scalar_formula(formula: Callable) -> Callable:
    """The scalar version of ``formula`` (module docstring); cached per function.

    The helper formulas it calls (functions of a ``ttr_*`` module) are converted in turn.
    """
    if formula in _SCALAR:
        return _SCALAR[formula]
    lines, first = inspect.getsourcelines(formula)
    tree = ast.parse(textwrap.dedent("".join(lines)))
    ast.increment_lineno(tree, first - 1)  # tracebacks name the formula's own lines
    function = tree.body[0]
    function.decorator_list = []
    inline = _Inline(formula.__globals__)
    tree = ast.fix_missing_locations(inline.visit(tree))
    namespace = dict(formula.__globals__)
    namespace["_scalar_minimum"] = scalar_minimum
    namespace.update({f"_scalar_{name}": scalar_formula(helper) for name, helper in inline.helpers.items()})
    exec(compile(tree, inspect.getsourcefile(formula) or "<formula>", "exec"), namespace)  # noqa: S102
    scalar = namespace[function.name]
    scalar.__qualname__ = f"{formula.__qualname__} (scalar)"
    _SCALAR[formula] = scalar
    return scalar
