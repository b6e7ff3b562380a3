"""A content-addressed cache of solved TTR functions.

The key hashes everything that determines the solution: the model class and
parameters, the grid, the goal and obstacles, the solver and its settings, and
the library version. Files live in the platformdirs user cache directory, or in
``TTR_CACHE_DIR`` when set. Writes go through a temporary file and a rename, so
a crash never leaves a half-written entry; a corrupted entry is reported,
removed and recomputed, never returned.
"""

from __future__ import annotations

import logging
import os
import re
import warnings
from pathlib import Path
from typing import Any

import platformdirs

from ttr_core._version import __version__
from ttr_core.errors import CacheError
from ttr_core.hashing import stable_hash
from ttr_core.load import load_ttr

logger = logging.getLogger(__name__)

CACHE_DIR_ENV = "TTR_CACHE_DIR"
KEY_PATTERN = re.compile(r"[0-9a-f]{32}")
"""Cache keys: :func:`cache_key` gives 32 hex digits."""


class CacheCorruptedWarning(UserWarning):
    """A cache entry failed validation and is being recomputed."""


class CacheWriteWarning(UserWarning):
    """A solved TTR could not be written to the cache (read-only folder, full disk); it is returned anyway."""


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

    @staticmethod
    def is_key(key: str) -> bool:
        """True for the names the cache writes: 32 lowercase hex digits (no path separators, no dots)."""
        return isinstance(key, str) and KEY_PATTERN.fullmatch(key) is not None

    def path(self, key: str) -> Path:
        """File path of the entry ``key``.

        Raises:
            CacheError: ``key`` is not a cache key (so no path outside the cache is ever built).
        """
        if not self.is_key(key):
            raise CacheError(f"{key!r} is not a TTR cache key (32 hex digits, as `ttr cache list` shows them)")
        return self.directory / f"{key}.npz"

    def get(self, key: str, **policies: Any) -> Any | None:
        """The stored artifact, or None when absent, not a key, or corrupted (a corrupted entry is deleted)."""
        if not self.is_key(key):
            return None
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
        path = artifact.save(self.path(key))
        logger.info("cached %s", path)
        return path

    def entries(self) -> list[Path]:
        """Every stored entry: the ``<key>.npz`` files of the folder; other files are not the cache's."""
        if not self.directory.exists():
            return []
        return sorted(p for p in self.directory.glob("*.npz") if self.is_key(p.stem))

    def clear(self) -> int:
        """Delete every entry the cache wrote (never another file in its folder); returns how many."""
        removed = 0
        for path in self.entries():
            path.unlink(missing_ok=True)
            removed += 1
        return removed
