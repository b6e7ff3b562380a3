"""Files written whole or not at all: a temporary file beside the target, renamed over it.

Every writer of the project's files (artifacts, results, pages, fitted configs) goes through
:func:`replacing`, so an interrupted write never leaves a half-written file behind.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO


@contextlib.contextmanager
def replacing(path: str | os.PathLike, mode: str = "wb") -> Iterator[IO]:
    """Open a temporary file in ``path``'s folder; when the block ends without an error, flush
    it to disk and rename it over ``path`` (atomic on POSIX); on an error, remove it.

    The file keeps the permissions of the one it replaces (0644 for a new one). Text mode
    writes newlines as given (``newline=""``, as the csv module wants).

    Example:
        >>> import tempfile, pathlib
        >>> target = pathlib.Path(tempfile.mkdtemp()) / "notes.txt"
        >>> with replacing(target, "w") as fh:
        ...     _ = fh.write("done")
        >>> target.read_text(), oct(target.stat().st_mode & 0o777)
        ('done', '0o644')
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # a unique temporary name per call: threads and processes writing the same file never share one
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    tmp = Path(name)
    try:
        os.chmod(tmp, stat.S_IMODE(path.stat().st_mode) if path.exists() else 0o644)
        with os.fdopen(fd, mode, **({} if "b" in mode else {"newline": ""})) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` whole or not at all (:func:`replacing`)."""
    with replacing(path, "w") as handle:
        handle.write(text)
    return Path(path)
