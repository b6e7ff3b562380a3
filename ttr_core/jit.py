"""A one-line notice while numba compiles: the first run of a kernel says why it waits.

numba compiles a kernel at its first call and keeps the machine code on disk
(``cache=True``), so only a fresh install waits, for seconds. :func:`compile_notice`
prints one line to stderr if the call it wraps takes longer than ``delay`` seconds and
the kernels had not been compiled in this process yet; a cache hit or a warm call prints
nothing and costs one attribute check.

Example:
    >>> import numba
    >>> @numba.njit
    ... def double(x):
    ...     return 2 * x
    >>> with compile_notice([double], "the doubling kernel"):
    ...     double(21)
    42
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

NOTICE_DELAY_S = 1.0
"""A call that takes longer than this prints the notice."""


def compiled(kernels: Sequence[Any]) -> bool:
    """Whether ``kernels`` is not empty and every numba dispatcher in it has a compiled signature."""
    return bool(kernels) and all(getattr(kernel, "signatures", None) for kernel in kernels)


@contextmanager
def compile_notice(kernels: Sequence[Any], what: str, delay: float = NOTICE_DELAY_S) -> Iterator[None]:
    """Print ``ttr: compiling <what> ...`` to stderr if the wrapped call is slow and ``kernels`` were cold.

    Args:
        kernels: the numba dispatchers the call compiles; empty: the caller knows they are cold.
        what: what they compute, for the notice.
        delay: seconds before the notice appears.
    """
    if compiled(kernels):
        yield
        return
    timer = threading.Timer(delay, lambda: print(
        f"ttr: compiling {what} with numba (first run only; cached on disk afterwards) ...",
        file=sys.stderr, flush=True))  # fmt: skip
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
