"""A formula's one-step version in plain Python: the selections of :mod:`ttr_core.runtime.elementwise` written out.

A transform formula runs once per env step in the single-env wrapper, where each call of
:func:`~ttr_core.runtime.elementwise.where` or :func:`~ttr_core.runtime.elementwise.minimum` (a type test,
then the selection) costs more than the arithmetic itself. :func:`scalar_formula` compiles
the formula's own source a second time with those calls replaced by Python's conditional
expression (``where(c, a, b)`` becomes ``(a if c else b)``, ``not_(c)`` becomes
``(not c)``, ``minimum(a, b)`` a two-argument compare) and with each helper formula it
calls replaced by that helper's scalar version. The helpers' bodies are inlined (a Python call costs
more than its arithmetic), and with ``parts`` the version returns the parts as a dict. The
definition stays one function; the scalar version is derived from it, and ``tests/core/runtime/test_scalar_formula.py`` checks both
give the same bits on random steps.

Example:
    >>> from ttr_core.runtime.elementwise import minimum, where
    >>> def clipped(x, bound):
    ...     return where(x > 0.0, minimum(x, bound), 0.0)
    >>> fast = scalar_formula(clipped)
    >>> fast(3.0, 2.0), fast(-1.0, 2.0)
    (2.0, 0.0)
"""

from __future__ import annotations

import ast
import copy
import inspect
import itertools
import textwrap
from collections.abc import Callable
from types import FunctionType

_SCALAR: dict[tuple, Callable] = {}  # (formula, parts) -> its scalar version
_ELEMENTWISE = "ttr_core.runtime.elementwise"


def scalar_minimum(a: float, b: float) -> float:
    """:func:`~ttr_core.runtime.elementwise.minimum` of two numbers (NaN stays NaN)."""
    return b if a > b else a


def _trivial(node: ast.AST) -> bool:
    """True for an expression cheap to evaluate twice: a name, a constant, or ``name.attribute``."""
    return isinstance(node, (ast.Name, ast.Constant)) or (isinstance(node, ast.Attribute)
                                                          and isinstance(node.value, ast.Name))


class _Rename(ast.NodeTransformer):
    def __init__(self, mapping: dict[str, ast.expr]) -> None:
        self.mapping = mapping

    def visit_Name(self, node: ast.Name) -> ast.AST:
        if node.id not in self.mapping:
            return node
        target = self.mapping[node.id]
        if isinstance(node.ctx, ast.Store):
            return ast.Name(id=target.id, ctx=ast.Store())
        return copy.deepcopy(target)


class _Body:
    """A formula's body rewritten for scalars: its parameters, its statements and its returned expression."""

    def __init__(self, function: FunctionType, counter: itertools.count) -> None:
        lines, first = inspect.getsourcelines(function)
        tree = ast.parse(textwrap.dedent("".join(lines)))
        ast.increment_lineno(tree, first - 1)  # tracebacks name the formula's own lines
        definition = tree.body[0]
        body = [node for node in definition.body if not _is_docstring(node)]
        if not body or not isinstance(body[-1], ast.Return) or not all(_is_simple_assign(n) for n in body[:-1]):
            raise ValueError(f"{function.__qualname__}: a formula is assignments to names, then one return")
        self.definition, self.params = definition, [a.arg for a in definition.args.args]
        self.names, self.counter, self.prelude = function.__globals__, counter, []
        self.statements = []
        for node in body[:-1]:
            node.value = self._expr(node.value)
            self.statements += [*self.prelude, node]
            self.prelude = []
        self.result = self._expr(body[-1].value)
        self.statements += self.prelude
        self.locals = [name.id for n in self.statements if isinstance(n, ast.Assign)
                       for name in ast.walk(n.targets[0]) if isinstance(name, ast.Name)]

    def _temp(self, value: ast.expr) -> ast.Name:
        name = f"_t{next(self.counter)}"
        self.prelude.append(ast.Assign(targets=[ast.Name(id=name, ctx=ast.Store())], value=value))
        return ast.Name(id=name, ctx=ast.Load())

    def _expr(self, node: ast.expr) -> ast.expr:
        return _Calls(self).visit(node)


class _Calls(ast.NodeTransformer):
    def __init__(self, body: _Body) -> None:
        self.body = body

    def visit_Call(self, node: ast.Call) -> ast.AST:
        self.generic_visit(node)
        target = self.body.names.get(node.func.id) if isinstance(node.func, ast.Name) else None
        module, name, args = getattr(target, "__module__", ""), getattr(target, "__name__", None), node.args
        if module == _ELEMENTWISE and name == "where" and len(args) == 3:
            return ast.IfExp(test=args[0], body=args[1], orelse=args[2])
        if module == _ELEMENTWISE and name == "not_" and len(args) == 1:
            return ast.UnaryOp(op=ast.Not(), operand=args[0])
        if module == _ELEMENTWISE and name == "minimum" and len(args) == 2:
            a, b = (arg if _trivial(arg) else self.body._temp(arg) for arg in args)
            return ast.IfExp(test=ast.Compare(left=a, ops=[ast.Gt()], comparators=[b]), body=copy.deepcopy(b),
                             orelse=copy.deepcopy(a))
        if isinstance(target, FunctionType) and module.startswith("ttr_") and module != _ELEMENTWISE and not node.keywords:
            return self._inline(target, args)
        return node

    def _inline(self, helper: FunctionType, args: list[ast.expr]) -> ast.expr:
        """The helper's body into the prelude, its parameters bound to ``args``; its result expression."""
        inner = _Body(helper, self.body.counter)
        mapping = {}
        for param, arg in zip(inner.params, args, strict=True):  # a parameter the body reassigns gets a variable
            mapping[param] = arg if _trivial(arg) and param not in inner.locals else self.body._temp(arg)
        mapping.update({name: ast.Name(id=f"_t{next(self.body.counter)}", ctx=ast.Load())
                        for name in inner.locals if name not in mapping})
        rename = _Rename(mapping)
        self.body.prelude += [rename.visit(copy.deepcopy(node)) for node in inner.statements]
        return rename.visit(copy.deepcopy(inner.result))


def _is_docstring(node: ast.stmt) -> bool:
    return isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)


def _is_simple_assign(node: ast.stmt) -> bool:
    return isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], (ast.Name, ast.Tuple))


class _Fields(ast.NodeTransformer):
    """``x.field`` as the parameter ``x_field``."""

    def __init__(self, name: str, fields: tuple[str, ...]) -> None:
        self.name, self.fields, self.other_use = name, fields, False

    def visit_Attribute(self, node: ast.Attribute) -> ast.AST:
        if isinstance(node.value, ast.Name) and node.value.id == self.name and node.attr in self.fields:
            return ast.Name(id=f"{self.name}_{node.attr}", ctx=ast.Load())
        return self.generic_visit(node)

    def visit_Name(self, node: ast.Name) -> ast.AST:
        self.other_use |= node.id == self.name
        return node


def scalar_formula(formula: Callable, parts: tuple[str, ...] | None = None,
                   fields: tuple[str, ...] | None = None, *, bind: dict[str, float] | None = None,
                   signature: tuple[str, ...] | None = None, extra_parts: dict[str, str] | None = None) -> Callable:
    """The scalar version of ``formula`` (module docstring); cached per function and options.

    Args:
        formula: a transform formula (assignments to names, then ``return reward, *parts``).
        parts: if given, the version returns ``(reward, {part: value})`` instead of the flat tuple;
            the names are the dict's keys (``"ttr/progress"`` as well as ``"progress"``).
        fields: if given, the fields of the formula's first argument (a named tuple): the version
            takes them as separate arguments instead (no tuple to build per step), named
            ``<argument>_<field>``.
        bind: arguments (by their name after ``fields``) fixed to numbers: they become constants in
            the code and leave the signature (a transform's parameters and ``gamma``, fixed for a run).
        signature: the version's arguments in this order, instead of the formula's; names the body
            does not read are accepted and ignored (so that every transform's version has one
            signature).
        extra_parts: with ``parts``, more entries ``{key: argument}`` of the returned dict, after the
            formula's parts; a key the parts already have keeps the formula's value.

    Raises:
        ValueError: the formula is not assignments followed by one return, an argument is neither
            in ``signature`` nor in ``bind``, or ``extra_parts`` comes without ``parts``.
    """
    options = (tuple(sorted((name, repr(value)) for name, value in (bind or {}).items())), signature,
               tuple((extra_parts or {}).items()))
    key = (formula, parts, fields, options)
    if key in _SCALAR:
        return _SCALAR[key]
    body = _Body(formula, itertools.count())
    result = body.result
    if extra_parts and parts is None:
        raise ValueError(f"{formula.__qualname__}: extra_parts needs parts")
    if parts is not None:
        if not isinstance(result, ast.Tuple) or len(result.elts) != len(parts) + 1:
            raise ValueError(f"{formula.__qualname__}: returns no (reward, *parts) tuple of {len(parts) + 1}")
        extra = [(k, v) for k, v in (extra_parts or {}).items() if k not in parts]
        result = ast.Tuple(elts=[result.elts[0], ast.Dict(
            keys=[ast.Constant(p) for p in (*parts, *(k for k, _ in extra))],
            values=[*result.elts[1:], *(ast.Name(id=v, ctx=ast.Load()) for _, v in extra)])], ctx=ast.Load())
    definition = body.definition
    definition.decorator_list, definition.body = [], [*body.statements, ast.Return(value=result)]
    if fields is not None:
        first = definition.args.args[0].arg
        unpack = _Fields(first, fields)
        definition.body = [unpack.visit(node) for node in definition.body]
        if unpack.other_use:
            raise ValueError(f"{formula.__qualname__}: {first} is used other than by its fields")
        definition.args.args = [ast.arg(arg=f"{first}_{f}") for f in fields] + definition.args.args[1:]
    if bind:
        if any(name in body.locals for name in bind):
            raise ValueError(f"{formula.__qualname__}: a bound argument is assigned in the body")
        constants = _Rename({name: ast.Constant(float(value)) for name, value in bind.items()})
        definition.body = [constants.visit(node) for node in definition.body]
        definition.args.args = [a for a in definition.args.args if a.arg not in bind]
    if signature is not None:
        if any(name in body.locals for name in signature):
            raise ValueError(f"{formula.__qualname__}: a signature name is assigned in the body")
        missing = [a.arg for a in definition.args.args if a.arg not in signature]
        if missing:
            raise ValueError(f"{formula.__qualname__}: arguments {missing} are neither in the signature nor bound")
        definition.args.args = [ast.arg(arg=name) for name in signature]
    definition.args.defaults = []
    module = ast.fix_missing_locations(ast.Module(body=[definition], type_ignores=[]))
    namespace = dict(formula.__globals__)
    exec(compile(module, inspect.getsourcefile(formula) or "<formula>", "exec"), namespace)  # noqa: S102
    scalar = namespace[definition.name]
    scalar.__qualname__ = f"{formula.__qualname__} (scalar)"
    _SCALAR[key] = scalar
    return scalar
