"""The grid TTR artifact: time-to-reach values on a grid, plus where they came from.

:class:`TTRFunction` is what solvers return and what reward transforms read. It
evaluates numpy batches with a compiled kernel and torch batches on their own
device (torch is imported only when a tensor is passed), and saves to ``.npz``
(``allow_pickle=False``) with a JSON metadata record and a content hash that
loading checks.

Policies:
    * ``outside``: what a state beyond a non-periodic grid bound gets.
      ``"clamp"`` (default) clamps it to the boundary and flags it,
      ``"cap"`` returns the unreachable cap, ``"nan"`` returns NaN and
      ``"raise"`` raises :class:`~ttr_core.errors.StateShapeError`.
    * ``unreachable_value``: the finite value that replaces ``+inf`` cells
      (unreachable states, obstacles) before interpolation. Defaults to the
      largest finite value on the grid, so an unreachable state is never better
      than the worst reachable one.

Capped cells at a boundary: an unreachable node next to a reachable one (any of its
``3**n`` neighbours, periodic axes wrapped) reads the largest of its reachable neighbours'
values instead of the cap (:func:`lookup_values`). A free state between the last reachable
node and an obstacle node then interpolates reachable values only, not a blend with the
cap: before, a band one cell wide around every obstacle read up to the cap, a spike that
a progress reward turned into a penalty for driving near a wall (``docs/results.md``,
finding 4). The cap starts one node inside the unreachable set, where a state is in
collision anyway; :attr:`TTRFunction.values` keep their ``+inf``.
"""

from __future__ import annotations

import copy
import functools
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core._version import __version__
from ttr_core.artifact.base import (
    OutsidePolicy,
    TTRArtifact,
    atomic_savez,
    metadata_digest,
    read_artifact_file,
)
from ttr_core.artifact.interpolate import (
    interpolate_numpy,
    interpolate_torch,
    one_state_args,
    one_state_kernel,
)
from ttr_core.errors import CacheError, StateShapeError
from ttr_core.hashing import array_hash
from ttr_core.problem.grid import Grid
from ttr_core.runtime.arrays import is_tensor as _is_tensor


class TTRFunction(TTRArtifact):
    """A time-to-reach function sampled on a grid.

    Args:
        values: TTR values of shape ``grid.shape``; ``+inf`` marks unreachable cells.
        grid: the grid the values live on.
        metadata: provenance (model, solver, goal, version); kept as given and
            completed with the grid, version and content hash.
        outside: out-of-grid policy, see the module docstring.
        unreachable_value: cap that replaces ``+inf``; default the largest finite value.

    Example:
        >>> grid = Grid((0.0,), (1.0,), (3,))
        >>> phi = TTRFunction(np.array([0.0, 1.0, 2.0]), grid)
        >>> phi(np.array([[0.25], [2.0]])).tolist()
        [0.5, 2.0]
        >>> phi.evaluate(np.array([[2.0]]))[1].tolist()
        [True]
    """

    def __init__(
        self,
        values: np.ndarray,
        grid: Grid,
        metadata: dict | None = None,
        *,
        outside: OutsidePolicy = "clamp",
        unreachable_value: float | None = None,
    ) -> None:
        values = np.asarray(values)
        if values.shape != grid.shape:
            raise StateShapeError(f"values must have the grid's shape {grid.shape}; got {values.shape}")
        if values.dtype != np.float64:
            raise CacheError(f"TTR values must be float64; got dtype {values.dtype}")
        self.values = values
        self.grid = grid
        self.outside = outside  # validated by the property
        finite = values[np.isfinite(values)]
        if unreachable_value is None:
            unreachable_value = float(finite.max()) if finite.size else 0.0
        self._set_cap(float(unreachable_value))
        self._values_digest = array_hash(values)[:32]  # values are never modified after this
        self.metadata = dict(metadata or {})
        self.metadata.setdefault("library_version", __version__)
        self.metadata["kind"] = "grid"
        self.metadata["grid"] = grid.to_dict()
        self.metadata["content_hash"] = self.content_hash

    state_dim = property(lambda self: self.grid.ndim, doc="State dimension ``n``.")
    spacing = property(lambda self: self.grid.spacing, doc="Grid spacing per dimension.")

    @property
    def content_hash(self) -> str:
        """SHA-256 over the values and the metadata (excluding this hash)."""
        meta = {k: v for k, v in self.metadata.items() if k != "content_hash"}
        return self._values_digest + metadata_digest(meta)

    def _set_cap(self, cap: float) -> None:
        self.cap = cap
        self._capped = lookup_values(self.values, self.grid, cap)
        self._one_args = one_state_args(self._capped, self.grid)  # the single-state kernel's
        self._one_shape = (self.grid.ndim,)
        self._one_kernel = one_state_kernel(self.grid.ndim)
        self._one = self._one_state()
        self._torch_cache: dict[tuple, Any] = {}

    def _raw(self, states: Any) -> tuple[Any, Any]:
        if _is_tensor(states):
            key = (str(states.device), states.dtype)
            if key not in self._torch_cache:
                import torch

                self._torch_cache[key] = torch.as_tensor(self._capped, dtype=states.dtype, device=states.device)
            return interpolate_torch(self._torch_cache[key], self.grid, states)
        return interpolate_numpy(self._capped, self.grid, states)

    def evaluate_one(self, state: np.ndarray) -> tuple[float, bool]:
        """``(phi, outside)`` of one numpy state ``(n,)`` as Python scalars, without batch overhead."""
        plain = type(state) is np.ndarray and state.dtype == np.float64 and state.flags.c_contiguous
        point = state if plain else np.ascontiguousarray(state, dtype=np.float64)  # the kernel reads it as (1, n)
        if point.shape != self._one_shape:
            return super().evaluate_one(state)  # the general path raises the shape error
        return self._one(point)

    def one_state_function(self) -> Callable[[np.ndarray], tuple[float, bool]]:
        """``point -> (phi, outside)`` for a C-contiguous float64 ``(n,)`` state: the compiled
        one-state kernel with no checks in front (see :meth:`TTRArtifact.one_state_function`)."""
        return self._one

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        del state["_one"]  # a closure: rebuilt on unpickling
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._one = self._one_state()

    @property
    def outside(self) -> OutsidePolicy:
        """The out-of-grid policy (see the module docstring); setting it re-picks the one-state function."""
        return self._outside

    @outside.setter
    def outside(self, policy: OutsidePolicy) -> None:
        self._check_policy(policy)
        self._outside = policy
        if "_one_kernel" in self.__dict__:
            self._one = self._one_state()

    def _one_state(self) -> Callable[[np.ndarray], tuple[float, bool]]:
        kernel, args = self._one_kernel, self._one_args
        if self._outside == "clamp":  # the kernel's own answer: a partial puts no Python frame in front of it
            return functools.partial(kernel, *args)
        general = super().evaluate_one

        def one(point: np.ndarray) -> tuple[float, bool]:
            value, outside = kernel(*args, point)
            if outside:
                return general(point)  # raise / cap / nan through the general path
            return value, outside

        return one

    def with_policy(self, outside: OutsidePolicy | None = None, unreachable_value: float | None = None) -> TTRFunction:
        """A copy sharing the values (and their hash), with other policies."""
        clone = copy.copy(self)
        clone.metadata = dict(self.metadata)
        if outside is not None:
            clone.outside = outside  # validated; re-picks the clone's one-state function
        if unreachable_value is not None:
            clone._set_cap(float(unreachable_value))
        else:
            clone._torch_cache = {}
            clone._one = clone._one_state()  # bound to the clone, not to this function
        return clone

    def save(self, path: str | os.PathLike) -> Path:
        """Write atomically to ``path`` (``.npz``); returns the path."""
        return atomic_savez(Path(path), {"values": self.values}, self.metadata)

    @classmethod
    def load(cls, path: str | os.PathLike, **policies: Any) -> TTRFunction:
        """Read a file written by :meth:`save`, checking dtype, shape and hash.

        Raises:
            CacheError: the file is truncated, corrupted or inconsistent.
        """
        arrays, metadata = read_artifact_file(path)
        if metadata.get("kind") != "grid":
            raise CacheError(f"{path} holds a {metadata.get('kind')!r} artifact, not a TTRFunction; use load_ttr")
        return cls.from_arrays(arrays, metadata, path, **policies).verified(metadata, path)

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], metadata: dict, path: Any = "<arrays>",
                    **policies: Any) -> TTRFunction:
        """Rebuild from the arrays and metadata that :meth:`save` wrote, checking shape and dtype.

        Raises:
            CacheError: the values do not match the grid the metadata promises.
        """
        try:
            grid = Grid(**metadata["grid"])
            values = arrays["values"]
        except KeyError as exc:
            raise CacheError(f"TTR file {path} lacks the field {exc}; it was not written by ttr-shaping") from exc
        except (TypeError, ValueError) as exc:  # extra or malformed grid fields, a one-point grid
            raise CacheError(f"TTR file {path} has a malformed grid record ({exc}); it was not written by "
                             "ttr-shaping. Delete it and solve again.") from exc
        if values.shape != grid.shape or values.dtype != np.float64:
            raise CacheError(
                f"TTR file {path} holds values of shape {values.shape} and dtype {values.dtype}; "
                f"its metadata promises {grid.shape} float64"
            )
        return cls(values, grid, metadata, **policies)


def lookup_values(values: np.ndarray, grid: Grid, cap: float) -> np.ndarray:
    """The array the interpolation reads: ``values`` with ``+inf`` replaced, float64 ``grid.shape``.

    An unreachable node with a reachable node among its ``3**n`` neighbours (periodic axes
    wrapped, the others not) takes the largest reachable neighbour's value; every other
    unreachable node takes ``cap``. See the module docstring.

    Example:
        >>> grid = Grid((0.0,), (4.0,), (5,))
        >>> lookup_values(np.array([0.0, 1.0, np.inf, np.inf, np.inf]), grid, 9.0).tolist()
        [0.0, 1.0, 1.0, 9.0, 9.0]
    """
    from scipy.ndimage import maximum_filter

    finite = np.isfinite(values)
    if finite.all():
        return values.copy()
    modes = ["wrap" if d in grid.periodic else "constant" for d in range(grid.ndim)]
    neighbours = maximum_filter(np.where(finite, values, -np.inf), size=3, mode=modes, cval=-np.inf)
    edge = ~finite & np.isfinite(neighbours)
    return np.where(finite, values, np.where(edge, np.minimum(neighbours, cap), cap))
