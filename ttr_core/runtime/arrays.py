"""numpy or torch, chosen by the array: the few operations reward transforms need.

Transforms call :func:`namespace` on their input and use its functions, so the
same code evaluates numpy arrays on the CPU and torch tensors on their device.

Example:
    >>> xp = namespace(np.zeros(2))
    >>> xp.where(np.array([True, False]), 1.0, np.array([5.0, 6.0])).tolist()
    [1.0, 6.0]
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np


def is_tensor(array: Any) -> bool:
    """True for a torch tensor (without importing torch when it is not loaded)."""
    return type(array).__module__.startswith("torch") and hasattr(array, "device")


def host_array(array: Any, dtype: Any = float) -> np.ndarray:
    """A numpy copy on the host of a numpy array, a torch tensor (any device) or a sequence, as ``dtype``."""
    return np.asarray(array.detach().cpu() if hasattr(array, "detach") else array, dtype=dtype)


def _torch_namespace(like: Any) -> SimpleNamespace:
    import torch

    def asarray(value: Any, dtype: Any = None) -> Any:
        if value is None:
            return None
        if is_tensor(value):
            return value.to(dtype=dtype or value.dtype)
        return torch.as_tensor(np.asarray(value), device=like.device, dtype=dtype or like.dtype)

    def where(condition: Any, a: Any, b: Any) -> Any:
        a = a if is_tensor(a) else torch.as_tensor(a, device=like.device, dtype=like.dtype)
        b = b if is_tensor(b) else torch.as_tensor(b, device=like.device, dtype=like.dtype)
        return torch.where(asarray(condition, torch.bool), a, b)

    def minimum(a: Any, b: Any) -> Any:
        return torch.minimum(a, b if is_tensor(b) else torch.as_tensor(b, device=a.device, dtype=a.dtype))

    return SimpleNamespace(
        name="torch", asarray=asarray, where=where, minimum=minimum, sqrt=torch.sqrt, isnan=torch.isnan,
        remainder=torch.remainder, zeros=lambda n: torch.zeros(n, device=like.device, dtype=like.dtype),
        ones=lambda n: torch.ones(n, device=like.device, dtype=like.dtype), bool=torch.bool, float=like.dtype,
    )  # fmt: skip


_NUMPY = SimpleNamespace(
    name="numpy", asarray=lambda v, dtype=None: None if v is None else np.asarray(v, dtype=dtype),
    where=np.where, minimum=np.minimum, sqrt=np.sqrt, remainder=np.remainder, zeros=np.zeros, ones=np.ones,
    isnan=np.isnan, bool=bool, float=float,
)  # fmt: skip


def namespace(array: Any) -> SimpleNamespace:
    """The array functions matching ``array``: numpy's, or torch's on ``array.device``."""
    return _torch_namespace(array) if is_tensor(array) else _NUMPY
