"""What every TTR artifact shares: the outside policies, evaluation, the file format.

Two artifacts derive from :class:`TTRArtifact`: the grid TTR
(:class:`~ttr_core.artifact.ttr.TTRFunction`) and the max over subsystems
(:class:`~ttr_core.artifact.decomposed_ttr.DecomposedTTRFunction`); :func:`~ttr_core.artifact.load.load_ttr`
reads either. Files are ``.npz`` (``allow_pickle=False``) with a JSON metadata record,
written atomically.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import stat
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ttr_core.errors import CacheError, ConfigError, StateShapeError
from ttr_core.files import replacing
from ttr_core.hashing import canonical_json
from ttr_core.runtime.arrays import is_tensor as _is_tensor

OutsidePolicy = Literal["clamp", "cap", "nan", "raise"]
OUTSIDE_POLICIES = ("clamp", "cap", "nan", "raise")
FORMAT_VERSION = 1
"""The artifact file format; files record it, and a newer one is refused on load."""
MAX_ARTIFACT_ENV = "TTR_MAX_ARTIFACT_MB"


class TTRArtifact:
    """What every TTR artifact shares: input checking, the outside policy, evaluation
    (numpy or torch), the gradient and the content-hash check on load.

    A subclass sets ``state_dim``, ``outside``, ``metadata``, ``cap`` and ``spacing`` and
    implements ``_raw(states) -> (values, outside_flags)`` and ``content_hash``.
    """

    state_dim: int
    outside: OutsidePolicy
    metadata: dict

    def _check_policy(self, outside: str) -> None:
        if outside not in OUTSIDE_POLICIES:
            raise ConfigError(
                f"outside policy must be one of {OUTSIDE_POLICIES}; got {outside!r}",
                field="outside",
                value=outside,
            )

    def _prepare(self, states: Any) -> tuple[Any, bool]:
        if not _is_tensor(states):
            try:
                states = np.asarray(states, dtype=np.float64)
            except (TypeError, ValueError) as exc:  # ragged lists, strings, None
                raise StateShapeError(f"states must be an array of numbers of shape (N, {self.state_dim}) or "
                                      f"({self.state_dim},); got {type(states).__name__}: {exc}") from None
        single = states.ndim == 1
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

    def one_state_function(self) -> Callable[[np.ndarray], tuple[float, bool]]:
        """A function ``point -> (phi, outside)`` for one state ``(n,)``, for callers that look
        up one state per step (the single-env wrapper).

        The caller promises a C-contiguous float64 array of shape ``(n,)``, so the function
        can skip the checks of :meth:`evaluate_one`; it gives the same result. The default is
        :meth:`evaluate_one` itself.
        """
        return self.evaluate_one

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

    def verified(self, metadata: dict, path: Any) -> TTRArtifact:
        """``self`` if its content hash is the one ``metadata`` recorded.

        Raises:
            CacheError: the hashes differ (the file is corrupted).
        """
        if self.content_hash != metadata.get("content_hash"):
            raise CacheError(
                f"TTR file {path} fails its content-hash check (stored {metadata.get('content_hash')!r}, "
                f"computed {self.content_hash!r}); it is corrupted. Delete it and solve again."
            )
        return self


def metadata_digest(meta: dict) -> str:
    """The first 32 hex digits of the SHA-256 of ``meta`` as canonical JSON."""
    return hashlib.sha256(canonical_json(meta).encode()).hexdigest()[:32]


MARKER = "written_by_ttr_shaping"
"""The first member of every artifact file (``MARKER.npy``, its local header at byte 0): how the
cache knows a file is its own (:func:`has_marker`), even truncated; an ``np.savez`` archive of
a user's does not start with it."""
_HEAD = b"PK\x03\x04"


def is_regular_file(path: Path) -> bool:
    """True for a regular file, not a link, folder, FIFO or device (opening a FIFO would block)."""
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except OSError:
        return False


def has_marker(path: Path) -> bool:
    """Whether ``path`` is a regular file whose first zip member is :data:`MARKER` (an artifact this library wrote)."""
    if not is_regular_file(path):
        return False
    name = f"{MARKER}.npy".encode()
    try:
        with open(path, "rb") as fh:
            head = fh.read(30 + len(name))
    except OSError:
        return False
    return (len(head) == 30 + len(name) and head[:4] == _HEAD
            and int.from_bytes(head[26:28], "little") == len(name) and head[30:] == name)


def atomic_savez(path: Path, arrays: dict[str, np.ndarray], metadata: dict) -> Path:
    """Write an ``.npz`` opening with :data:`MARKER`, whole or not at all (:func:`ttr_core.files.replacing`)."""
    with replacing(path) as fh:
        members = {MARKER: np.array(FORMAT_VERSION), "metadata": np.array(json.dumps(metadata, sort_keys=True)),
                   "format_version": np.array(FORMAT_VERSION)}
        np.savez(fh, **members, **arrays)  # the marker first: its header opens the file
    return path


def read_artifact_file(path: str | os.PathLike) -> tuple[dict[str, np.ndarray], dict]:
    """The arrays and the metadata record of an artifact file (``allow_pickle=False``).

    Raises:
        FileNotFoundError: there is no such file.
        CacheError: naming the file, when it is truncated or corrupted.
    """
    path = Path(path)
    try:
        regular = stat.S_ISREG(os.stat(path).st_mode)  # a link to an artifact is read; a FIFO would block
    except FileNotFoundError:
        if not os.path.lexists(path):
            raise
        regular = False  # a dangling link
    except OSError:  # a looping link
        regular = False
    if not regular:
        raise CacheError(f"TTR file {path} is not a regular file (a folder, FIFO or broken link); it was not "
                         "written by ttr-shaping")
    try:
        with np.load(path, allow_pickle=False) as data:
            _check_sizes(path, data)
            arrays = {k: data[k] for k in data.files}
        arrays.pop(MARKER, None)
        metadata = json.loads(str(arrays.pop("metadata")))
        version = int(arrays.pop("format_version", FORMAT_VERSION))
    except FileNotFoundError:
        raise
    except CacheError:
        raise
    except Exception as exc:  # noqa: BLE001 - whatever a damaged file raises (a bad zip, header, JSON, nesting)
        raise CacheError(
            f"cannot read TTR file {path}: {type(exc).__name__}: {str(exc)[:200]}. The file is truncated or "
            "corrupted; delete it (or run `ttr cache clear`) and solve again."
        ) from None
    if version > FORMAT_VERSION:
        raise CacheError(f"TTR file {path} has format version {version}; this ttr-shaping reads up to "
                         f"{FORMAT_VERSION}. Upgrade ttr-shaping, or solve again.")
    if not isinstance(metadata, dict):
        raise CacheError(f"TTR file {path} has a metadata record of type {type(metadata).__name__}, not a mapping; "
                         "it was not written by ttr-shaping. Delete it and solve again.")
    for key, kind in METADATA_TYPES.items():
        if key in metadata and not isinstance(metadata[key], kind):
            raise CacheError(f"TTR file {path}: metadata field {key!r} is a {type(metadata[key]).__name__}, not a "
                             f"{kind.__name__}; the file is corrupted or was not written by ttr-shaping")
    return arrays, metadata


METADATA_TYPES = {"kind": str, "model": dict, "grid": dict, "content_hash": str,
                  "library_version": str}
"""The metadata fields that readers use, and their types (a forged ``model: [1]`` is refused, not crashed on)."""


def max_artifact_bytes() -> int:
    """The largest array an artifact file may hold: ``$TTR_MAX_ARTIFACT_MB`` MiB (default 16384)."""
    return int(float(os.environ.get(MAX_ARTIFACT_ENV, "16384")) * 2**20)


def _check_sizes(path: Path, data: Any) -> None:
    """Refuse, before reading them, members whose header promises more bytes than the file holds
    (a forged shape) or more than :func:`max_artifact_bytes` (a deflate bomb)."""
    limit = max_artifact_bytes()
    for info in data.zip.infolist():
        if info.file_size > limit:
            raise CacheError(f"TTR file {path}: member {info.filename} unpacks to {info.file_size:,} bytes, over the "
                             f"limit of {limit:,} ({MAX_ARTIFACT_ENV}); delete the file or raise the limit")
        with data.zip.open(info) as member:
            version = np.lib.format.read_magic(member)
            shape, _, dtype = (np.lib.format.read_array_header_1_0(member) if version == (1, 0)
                               else np.lib.format.read_array_header_2_0(member))
        nbytes = math.prod(shape) * dtype.itemsize
        if nbytes > info.file_size:
            raise CacheError(f"TTR file {path}: member {info.filename} claims shape {shape} ({nbytes:,} bytes) but "
                             f"holds {info.file_size:,}; the file is corrupted. Delete it and solve again.")
