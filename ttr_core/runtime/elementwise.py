"""Element-wise selection that runs on scalars, numpy arrays, torch tensors and inside numba.

A reward transform's formula is written once with these functions and plain arithmetic
(:mod:`ttr_plugins.transforms.step`). The same function body then runs

* on Python floats and bools: the single-env wrapper's path;
* on numpy arrays or torch tensors on any device: the batched path;
* compiled by numba on scalars, inside the fused batched kernel
  (:mod:`ttr_plugins.transforms.fused`), through the overloads registered below.

Conditions combine with ``&`` and ``|`` (valid for bools, bool arrays and tensors alike); use
:func:`not_` rather than ``~``, which turns the Python ``True`` into ``-2``.

Example:
    >>> where(True, 1.0, 2.0), minimum(3.0, 2.5), not_(False)
    (1.0, 2.5, True)
    >>> where(np.array([True, False]), 1.0, np.array([5.0, 6.0])).tolist()
    [1.0, 6.0]
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import types
from numba.extending import overload

from ttr_core.runtime.arrays import is_tensor


def where(condition: Any, a: Any, b: Any) -> Any:
    """``a`` where ``condition`` holds, else ``b``: element-wise on arrays and tensors."""
    if condition is True or condition is False or type(condition) is np.bool_:  # the one-step path, first
        return a if condition else b
    if is_tensor(condition):
        import torch

        return torch.where(condition, a, b)
    return np.where(condition, a, b)


def minimum(a: Any, b: float) -> Any:
    """The smaller of ``a`` and the number ``b`` (``b = inf``: ``a`` unchanged)."""
    if type(a) is not float:  # the one-step path (a Python float) first
        if isinstance(a, np.ndarray):
            return np.minimum(a, b)
        if is_tensor(a):
            return a.clamp(max=b)
    return b if a > b else a  # NaN stays NaN, as in np.minimum


def not_(condition: Any) -> Any:
    """Logical negation of a bool, a bool array or a bool tensor."""
    if condition is True or condition is False or type(condition) is np.bool_:
        return not condition
    return ~condition


@overload(where)
def _where_scalar(condition, a, b):  # noqa: ANN001, ANN202
    if isinstance(condition, types.Boolean):
        return lambda condition, a, b: a if condition else b
    return None


@overload(minimum)
def _minimum_scalar(a, b):  # noqa: ANN001, ANN202
    if isinstance(a, types.Number) and isinstance(b, types.Number):
        return lambda a, b: b if a > b else a
    return None


@overload(not_)
def _not_scalar(condition):  # noqa: ANN001, ANN202
    if isinstance(condition, types.Boolean):
        return lambda condition: not condition
    return None
