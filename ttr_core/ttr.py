"""The TTR artifact: time-to-reach values on a grid, plus where they came from.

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
"""

from __future__ import annotations

import copy
import hashlib
import json
import os
import zipfile
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ttr_core._version import __version__
from ttr_core.arrays import is_tensor as _is_tensor
from ttr_core.errors import CacheError, ConfigError, StateShapeError
from ttr_core.grid import Grid
from ttr_core.hashing import array_hash, canonical_json
from ttr_core.interpolate import interpolate_numpy, interpolate_torch

OutsidePolicy = Literal["clamp", "cap", "nan", "raise"]
_OUTSIDE_POLICIES = ("clamp", "cap", "nan", "raise")
FORMAT_VERSION = 1


class _Evaluable:
    """Shared input checking and policy handling for TTR artifacts."""

    state_dim: int
    outside: OutsidePolicy
    metadata: dict

    def _check_policy(self, outside: str) -> None:
        if outside not in _OUTSIDE_POLICIES:
            raise ConfigError(
                f"outside policy must be one of {_OUTSIDE_POLICIES}; got {outside!r}",
                field="outside",
                value=outside,
            )

    def _prepare(self, states: Any) -> tuple[Any, bool]:
        single = states.ndim == 1 if hasattr(states, "ndim") else np.ndim(states) == 1
        if not _is_tensor(states):
            states = np.asarray(states, dtype=np.float64)
        if single:
            states = states[None, :]
        if states.ndim != 2 or states.shape[1] != self.state_dim:
            raise StateShapeError(
                f"states must have shape (N, {self.state_dim}) or ({self.state_dim},) for this "
                f"{self.state_dim}-D TTR function; got shape {tuple(states.shape)}"
            )
        return states, single

    def __call__(self, states: Any) -> Any:
        """TTR values at ``states``: shape ``(N,)`` for a batch ``(N, n)``, a float for ``(n,)``.

        numpy in, numpy out; a torch tensor in gives a tensor on the same device.
        """
        return self._evaluate(states, with_flags=False)

    def evaluate(self, states: Any) -> tuple[Any, Any]:
        """Like ``__call__`` but also returns the boolean ``outside`` flags, shape ``(N,)``."""
        return self._evaluate(states, with_flags=True)

    def evaluate_one(self, state: np.ndarray) -> tuple[float, bool]:
        """``(phi, outside)`` of one numpy state ``(n,)`` as Python scalars (the single-env fast path)."""
        value, outside = self._evaluate(state, with_flags=True)
        return float(value), bool(outside)

    def _evaluate(self, states: Any, with_flags: bool) -> Any:
        states, single = self._prepare(states)
        values, outside = self._raw(states)
        if self.outside == "raise" and bool(outside.any()):
            first = int(np.flatnonzero(np.asarray(outside.cpu() if _is_tensor(outside) else outside))[0])
            raise StateShapeError(
                f"state {states[first].tolist()} (row {first}) is outside the TTR grid and the "
                "outside policy is 'raise'; use outside='clamp' to clamp it instead"
            )
        if self.outside in ("cap", "nan"):
            fill = self.cap if self.outside == "cap" else float("nan")
            if _is_tensor(values):
                values = values.masked_fill(outside, fill)
            else:
                values = np.where(outside, fill, values)
        if single:
            values, outside = values[0], outside[0]
            values = values if _is_tensor(values) else float(values)
            outside = outside if _is_tensor(outside) else bool(outside)
        return (values, outside) if with_flags else values

    def gradient(self, states: np.ndarray, step: float | None = None) -> np.ndarray:
        """Central-difference gradient of the interpolated TTR, shape ``(N, n)``."""
        states, _ = self._prepare(states)
        step = step if step is not None else 0.5 * min(self.spacing)
        grad = np.empty_like(states)
        for d in range(self.state_dim):
            offset = np.zeros(self.state_dim)
            offset[d] = step
            grad[:, d] = (self._raw(states + offset)[0] - self._raw(states - offset)[0]) / (2 * step)
        return grad


class TTRFunction(_Evaluable):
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
        self._check_policy(outside)
        self.values = values
        self.grid = grid
        self.outside = outside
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
        return self._values_digest + _meta_digest(meta)

    def _set_cap(self, cap: float) -> None:
        self.cap = cap
        self._capped = np.where(np.isfinite(self.values), self.values, cap)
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
        point = np.asarray(state, dtype=np.float64)
        if point.shape != (self.state_dim,):
            return super().evaluate_one(state)  # the general path raises the shape error
        value, outside = interpolate_numpy(self._capped, self.grid, point.reshape(1, -1))
        value, outside = float(value[0]), bool(outside[0])
        if outside and self.outside != "clamp":
            return super().evaluate_one(state)  # raise / cap / nan through the general path
        return value, outside

    def with_policy(self, outside: OutsidePolicy | None = None, unreachable_value: float | None = None) -> TTRFunction:
        """A copy sharing the values (and their hash), with other policies."""
        clone = copy.copy(self)
        clone.metadata = dict(self.metadata)
        if outside is not None:
            self._check_policy(outside)
            clone.outside = outside
        if unreachable_value is not None:
            clone._set_cap(float(unreachable_value))
        else:
            clone._torch_cache = {}
        return clone

    def save(self, path: str | os.PathLike) -> Path:
        """Write atomically to ``path`` (``.npz``); returns the path."""
        return _atomic_savez(Path(path), {"values": self.values}, self.metadata)

    @classmethod
    def load(cls, path: str | os.PathLike, **policies: Any) -> TTRFunction:
        """Read a file written by :meth:`save`, checking dtype, shape and hash.

        Raises:
            CacheError: the file is truncated, corrupted or inconsistent.
        """
        artifact = load_ttr(path, **policies)
        if not isinstance(artifact, TTRFunction):
            raise CacheError(f"{path} holds a {type(artifact).__name__}, not a TTRFunction")
        return artifact


def _meta_digest(meta: dict) -> str:
    return hashlib.sha256(canonical_json(meta).encode()).hexdigest()[:32]


def _atomic_savez(path: Path, arrays: dict[str, np.ndarray], metadata: dict) -> Path:
    """Write an ``.npz`` through a temporary file in the same folder, then rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "wb") as fh:
            np.savez(fh, metadata=np.array(json.dumps(metadata, sort_keys=True)), **arrays)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def load_ttr(path: str | os.PathLike, **policies: Any) -> TTRFunction | Any:
    """Load any TTR artifact (grid or decomposed), validating it.

    Raises:
        CacheError: naming the file and what is wrong with it.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        metadata = json.loads(str(arrays.pop("metadata")))
    except FileNotFoundError:
        raise
    except (zipfile.BadZipFile, EOFError, ValueError, OSError, KeyError, json.JSONDecodeError) as exc:
        raise CacheError(
            f"cannot read TTR file {path}: {type(exc).__name__}: {exc}. The file is truncated or "
            "corrupted; delete it (or run `ttr cache clear`) and solve again."
        ) from exc
    kind = metadata.get("kind")
    try:
        if kind == "grid":
            grid = Grid(**metadata["grid"])
            values = arrays["values"]
            if values.shape != grid.shape or values.dtype != np.float64:
                raise CacheError(
                    f"TTR file {path} holds values of shape {values.shape} and dtype {values.dtype}; "
                    f"its metadata promises {grid.shape} float64"
                )
            artifact = TTRFunction(values, grid, metadata, **policies)
        elif kind == "decomposed":
            from ttr_core.decomposed import DecomposedTTRFunction

            artifact = DecomposedTTRFunction.from_arrays(arrays, metadata, **policies)
        else:
            raise CacheError(f"TTR file {path} has unknown artifact kind {kind!r}")
    except KeyError as exc:
        raise CacheError(f"TTR file {path} lacks the field {exc}; it was not written by ttr-shaping") from exc
    if artifact.content_hash != metadata.get("content_hash"):
        raise CacheError(
            f"TTR file {path} fails its content-hash check (stored {metadata.get('content_hash')!r}, "
            f"computed {artifact.content_hash!r}); it is corrupted. Delete it and solve again."
        )
    return artifact
