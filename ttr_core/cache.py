"""A content-addressed cache of solved TTR functions.

The key hashes everything that determines the solution: the model class and
parameters, the grid, the goal and obstacles, the solver and its settings, and
the library version. Files live in the platformdirs user cache directory, or in
``TTR_CACHE_DIR`` when set. Writes go through a temporary file and a rename, so
a crash never leaves a half-written entry; a corrupted entry is reported,
removed and recomputed, never returned.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Any

import platformdirs

from ttr_core._version import __version__
from ttr_core.errors import CacheError
from ttr_core.hashing import stable_hash
from ttr_core.load import load_ttr

CACHE_DIR_ENV = "TTR_CACHE_DIR"


class CacheCorruptedWarning(UserWarning):
    """A cache entry failed validation and is being recomputed."""


def default_cache_dir() -> Path:
    """``$TTR_CACHE_DIR`` if set, else the platform's user cache dir for ttr-shaping."""
    env = os.environ.get(CACHE_DIR_ENV)
    return Path(env) if env else Path(platformdirs.user_cache_dir("ttr-shaping"))


def cache_key(description: dict[str, Any]) -> str:
    """Content key of a TTR problem description (model, grid, goal, obstacles, solver).

    The library version is mixed in, so an upgrade never reuses stale solutions.
    """
    return stable_hash({"problem": description, "library_version": __version__}, length=32)


class TTRCache:
    """A folder of ``<key>.npz`` TTR artifacts.

    Args:
        directory: where entries live; default :func:`default_cache_dir`.
    """

    def __init__(self, directory: str | os.PathLike | None = None) -> None:
        self.directory = Path(directory) if directory is not None else default_cache_dir()

    def path(self, key: str) -> Path:
        """File path of the entry ``key``."""
        return self.directory / f"{key}.npz"

    def get(self, key: str, **policies: Any) -> Any | None:
        """The stored artifact, or None when absent or corrupted (a corrupted file is deleted)."""
        path = self.path(key)
        if not path.exists():
            return None
        try:
            return load_ttr(path, **policies)
        except CacheError as exc:
            warnings.warn(f"{exc} Recomputing it.", CacheCorruptedWarning, stacklevel=2)
            path.unlink(missing_ok=True)
            return None

    def put(self, key: str, artifact: Any) -> Path:
        """Store ``artifact`` atomically under ``key``; returns its path."""
        return artifact.save(self.path(key))

    def entries(self) -> list[Path]:
        """Every stored entry."""
        return sorted(self.directory.glob("*.npz")) if self.directory.exists() else []

    def clear(self) -> int:
        """Delete every entry; returns how many were removed."""
        removed = 0
        for path in self.entries():
            path.unlink(missing_ok=True)
            removed += 1
        return removed
