"""A one-line notice while numba compiles: the first run of a kernel says why it waits.

numba compiles a kernel at its first call and keeps the machine code on disk
(``cache=True``), so only a fresh install (or a changed kernel) waits, for seconds.
:func:`compile_notice` listens for numba's ``"numba:compile"`` event, which fires only
when a kernel is really compiled (not when it is loaded from the disk cache), and prints
one line to stderr the first time it fires inside the block. A warm call costs the
listener's registration, about a microsecond. When the block ends after compiling, a second
line says how many kernels were compiled and how long it took.

Example:
    >>> import numba
    >>> @numba.njit
    ... def double(x):
    ...     return 2 * x
    >>> with compile_notice("the doubling kernel"):   # prints "ttr: compiling ..." to stderr
    ...     double(21)
    42
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager

from numba.core import event


class _CompileReport(event.Listener):
    """Prints the notice at the first compilation it hears of, and counts the top-level compilations."""

    def __init__(self, what: str) -> None:
        self.what, self.started, self.depth, self.kernels = what, None, 0, 0

    def on_start(self, ev: event.Event) -> None:
        if self.started is None:
            self.started = time.perf_counter()
            print(f"ttr: compiling {self.what} with numba (first run only; cached on disk afterwards) ...",
                  file=sys.stderr, flush=True)
        self.depth += 1

    def on_end(self, ev: event.Event) -> None:
        self.depth -= 1
        if self.depth == 0:  # a kernel the block called, not one of the helpers it inlines
            self.kernels += 1

    def report(self) -> None:
        """The closing line, if anything was compiled."""
        if self.started is not None:
            plural = "" if self.kernels == 1 else "s"
            print(f"ttr: compiled {self.kernels} kernel{plural} in {time.perf_counter() - self.started:.1f} s",
                  file=sys.stderr, flush=True)


@contextmanager
def compile_notice(what: str) -> Iterator[None]:
    """Print ``ttr: compiling <what> ...`` to stderr once if numba compiles a kernel inside the block.

    Args:
        what: what the kernels compute, for the notice.
    """
    listener = _CompileReport(what)
    try:
        with event.install_listener("numba:compile", listener):
            yield
    finally:
        listener.report()
