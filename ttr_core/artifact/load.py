"""Load any TTR artifact file: a grid TTR or a decomposed one, validated."""

from __future__ import annotations

import os
from typing import Any

from ttr_core.artifact.base import TTRArtifact, read_artifact_file
from ttr_core.artifact.decomposed_ttr import DecomposedTTRFunction
from ttr_core.artifact.ttr import TTRFunction
from ttr_core.errors import CacheError


def load_ttr(path: str | os.PathLike, **policies: Any) -> TTRArtifact:
    """Load any TTR artifact (grid or decomposed), checking its shape, dtype and content hash.

    Args:
        path: an ``.npz`` file written by ``save`` (or by the cache).
        **policies: ``outside`` and ``unreachable_value``, as for :class:`~ttr_core.artifact.ttr.TTRFunction`.

    Raises:
        CacheError: naming the file and what is wrong with it.
    """
    arrays, metadata = read_artifact_file(path)
    kind = metadata.get("kind")
    if kind == "grid":
        artifact: TTRArtifact = TTRFunction.from_arrays(arrays, metadata, path, **policies)
    elif kind == "decomposed":
        try:
            artifact = DecomposedTTRFunction.from_arrays(arrays, metadata, **policies)
        except (KeyError, TypeError) as exc:
            raise CacheError(f"TTR file {path} has a malformed decomposed record ({type(exc).__name__}: {exc}); "
                             "it was not written by ttr-shaping") from exc
    else:
        raise CacheError(f"TTR file {path} has unknown artifact kind {kind!r}")
    return artifact.verified(metadata, path)
