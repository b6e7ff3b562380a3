"""A content-addressed cache of solved TTR functions.

The key hashes everything that determines the solution: the model class and
parameters, the grid, the goal and obstacles, the solver and its settings, and
the library version. Files live in the platformdirs user cache directory, or in
``TTR_CACHE_DIR`` when set. Writes go through a temporary file and a rename, so
a crash never leaves a half-written entry; a corrupted entry is reported,
removed and recomputed, never returned.

The cache owns only what it can prove it wrote: a regular ``<key>.npz`` file that ends
with the artifact marker (:data:`~ttr_core.artifact.base.MARKER`), and its own temporary files
``.<key>.npz.*.tmp``. Anything else in the folder (a user's ``np.savez`` archive named
like a key, a folder, a FIFO, a link) is never opened for writing, moved or deleted: a
solve whose entry path is taken by such a file is returned uncached, with a warning.
"""

from __future__ import annotations

import logging
import os
import re
import time
import warnings
from pathlib import Path
from typing import Any

import platformdirs

from ttr_core._version import __version__
from ttr_core.artifact.base import has_marker, is_regular_file
from ttr_core.artifact.load import load_ttr
from ttr_core.errors import CacheError
from ttr_core.hashing import stable_hash

logger = logging.getLogger(__name__)

CACHE_DIR_ENV = "TTR_CACHE_DIR"
KEY_PATTERN = re.compile(r"[0-9a-f]{32}")
"""Cache keys: :func:`cache_key` gives 32 hex digits."""
CACHE_FORMAT = 2
"""2: entries open with the artifact marker (:data:`~ttr_core.artifact.base.MARKER`). Entries of format 1
have other keys, so they are never looked up; `ttr cache list` shows them as not the cache's."""
TEMP_PATTERN = re.compile(r"\.[0-9a-f]{32}\.npz\..+\.tmp")
"""The cache's temporary files (:func:`~ttr_core.artifact.base.atomic_savez`)."""
TEMP_GRACE_S = 60.0
"""A temporary file untouched for this long belongs to no live writer: :meth:`TTRCache.clear` sweeps it."""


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

    The library version and :data:`CACHE_FORMAT` are mixed in, so an upgrade never reuses stale
    solutions, and entries of an older format are never looked up.
    """
    return stable_hash({"problem": description, "library_version": __version__, "cache_format": CACHE_FORMAT},
                       length=32)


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
        """The stored artifact, or None when absent, not a key, or unusable.

        A corrupted entry of the cache's own is deleted (where the folder allows it); a
        file that is not the cache's is left alone, with a :class:`CacheCorruptedWarning`.
        """
        if not self.is_key(key):
            return None
        path = self.path(key)
        if not os.path.lexists(path):
            return None
        try:
            return load_ttr(path, **policies)
        except CacheError as exc:
            if not has_marker(path):
                warnings.warn(f"{exc} It is not a file the cache wrote, so it is left alone; the TTR is recomputed "
                              "and not cached until that file is moved.", CacheCorruptedWarning, stacklevel=2)
                return None
            warnings.warn(f"{exc} Recomputing it.", CacheCorruptedWarning, stacklevel=2)
            try:
                path.unlink(missing_ok=True)
            except OSError as unlink_error:  # a read-only cache: recompute all the same
                logger.info("could not remove the corrupted entry %s: %s", path, unlink_error)
            return None

    def put(self, key: str, artifact: Any) -> Path:
        """Store ``artifact`` atomically under ``key``; returns its path.

        Raises:
            FileExistsError: the entry's path holds a file the cache did not write (left alone).
            OSError: the folder is not writable.
        """
        path = self.path(key)
        if os.path.lexists(path) and not has_marker(path):
            raise FileExistsError(f"{path} exists and is not a file the cache wrote; it is left alone")
        path = artifact.save(path)
        logger.info("cached %s", path)
        return path

    def _named_like_entries(self) -> list[Path]:
        if not self.directory.is_dir():
            return []
        try:
            return sorted(p for p in self.directory.iterdir() if p.suffix == ".npz" and self.is_key(p.stem))
        except OSError:
            return []

    def entries(self) -> list[Path]:
        """The entries the cache wrote: regular ``<key>.npz`` files with the artifact marker."""
        return [p for p in self._named_like_entries() if has_marker(p)]

    def foreign(self) -> list[Path]:
        """Files named like entries that the cache did not write (no marker, or not a regular file)."""
        return [p for p in self._named_like_entries() if not has_marker(p)]

    def temporary_files(self, min_age_s: float = 0.0) -> list[Path]:
        """The cache's temporary files untouched for ``min_age_s`` seconds (orphans of killed writers)."""
        if not self.directory.is_dir():
            return []
        now, found = time.time(), []
        for path in self.directory.iterdir():
            if TEMP_PATTERN.fullmatch(path.name) and is_regular_file(path):
                try:
                    if now - path.lstat().st_mtime >= min_age_s:
                        found.append(path)
                except OSError:
                    continue
        return sorted(found)

    def clear(self) -> int:
        """Delete every entry the cache wrote and its orphaned temporary files (never another file); returns
        how many files it removed."""
        removed = 0
        for path in self.entries() + self.temporary_files(TEMP_GRACE_S):
            try:
                path.unlink()
            except FileNotFoundError:
                continue
            removed += 1
        return removed
