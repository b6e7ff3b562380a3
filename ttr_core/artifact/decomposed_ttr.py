"""TTR of a decomposed model: the max over subsystem TTR functions.

Each subsystem sees only its own state dimensions. A trajectory of the full
system reaches the full goal no sooner than each projected trajectory reaches its
projected goal, so ``max_k phi_k(s[dims_k])`` is a *lower bound* on the full TTR
(the paper's combination rule, Section "TTR Function as Approximate Reward").
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from ttr_core._version import __version__
from ttr_core.artifact.base import OutsidePolicy, TTRArtifact, atomic_savez, metadata_digest
from ttr_core.artifact.ttr import TTRFunction
from ttr_core.errors import CacheError
from ttr_core.problem.grid import Grid
from ttr_core.runtime.arrays import is_tensor as _is_tensor


class DecomposedTTRFunction(TTRArtifact):
    """Combine subsystem TTR functions with ``max`` to evaluate full states.

    Args:
        components: ``(dims, ttr)`` pairs; ``ttr`` is defined on ``state[:, dims]``.
        state_dim: dimension ``n`` of the full state.
        metadata: provenance record.
        outside: out-of-grid policy applied to each component.

    Example:
        >>> g = Grid((0.0,), (1.0,), (2,))
        >>> a = TTRFunction(np.array([0.0, 1.0]), g)
        >>> b = TTRFunction(np.array([0.0, 3.0]), g)
        >>> phi = DecomposedTTRFunction([((0,), a), ((1,), b)], state_dim=2)
        >>> float(phi(np.array([0.5, 0.5])))
        1.5
    """

    def __init__(
        self,
        components: list[tuple[tuple[int, ...], TTRFunction]],
        state_dim: int,
        metadata: dict | None = None,
        *,
        outside: OutsidePolicy = "clamp",
    ) -> None:
        self._check_policy(outside)
        self.components = [(tuple(int(d) for d in dims), ttr.with_policy(outside="clamp")) for dims, ttr in components]
        self.state_dim = int(state_dim)
        self.outside = outside
        self.cap = max(t.cap for _, t in self.components)
        spacing = [np.inf] * self.state_dim
        for dims, ttr in self.components:
            for d, h in zip(dims, ttr.spacing, strict=True):
                spacing[d] = min(spacing[d], h)
        self.spacing = tuple(spacing)
        self.metadata = dict(metadata or {})
        self.metadata.setdefault("library_version", __version__)
        self.metadata["kind"] = "decomposed"
        self.metadata["state_dim"] = self.state_dim
        self.metadata["components"] = [
            {"dims": list(dims), "grid": ttr.grid.to_dict()} for dims, ttr in self.components
        ]
        self.metadata["content_hash"] = self.content_hash

    @property
    def content_hash(self) -> str:
        """Hash over every component's values and the metadata."""
        meta = {k: v for k, v in self.metadata.items() if k != "content_hash"}
        return "".join(t.content_hash[:8] for _, t in self.components) + metadata_digest(meta)

    def _raw(self, states: Any) -> tuple[Any, Any]:
        results = [ttr._raw(states[:, list(dims)]) for dims, ttr in self.components]
        values, outside = results[0]
        for v, o in results[1:]:
            if _is_tensor(values):
                import torch

                values, outside = torch.maximum(values, v), outside | o
            else:
                values, outside = np.maximum(values, v), outside | o
        return values, outside

    def save(self, path: str | os.PathLike) -> Path:
        """Write all components to one ``.npz`` atomically."""
        arrays = {f"values_{i}": ttr.values for i, (_, ttr) in enumerate(self.components)}
        return atomic_savez(Path(path), arrays, self.metadata)

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray], metadata: dict, **policies: Any) -> DecomposedTTRFunction:
        """Rebuild from the arrays and metadata that :meth:`save` wrote."""
        components = []
        for i, spec in enumerate(metadata["components"]):
            grid = Grid(**spec["grid"])
            values = arrays[f"values_{i}"]
            if values.shape != grid.shape or values.dtype != np.float64:
                raise CacheError(f"component {i} has shape {values.shape}, dtype {values.dtype}; expected {grid.shape} float64")
            components.append((tuple(spec["dims"]), TTRFunction(values, grid)))
        return cls(components, metadata["state_dim"], metadata, **policies)
