"""A one-line notice while numba compiles: the first run of a kernel says why it waits.

numba compiles a kernel at its first call and keeps the machine code on disk
(``cache=True``), so only a fresh install (or a changed kernel) waits, for seconds.
:func:`compile_notice` listens for numba's ``"numba:compile"`` event, which fires only
when a kernel is really compiled (not when it is loaded from the disk cache), and prints
one line to stderr the first time it fires inside the block. A warm call costs the
listener's registration, about a microsecond.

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
from collections.abc import Iterator
from contextlib import contextmanager

from numba.core import event


class _FirstCompile(event.Listener):
    """Prints the notice at the first compilation it hears of."""

    def __init__(self, what: str) -> None:
        self.what, self.told = what, False

    def on_start(self, ev: event.Event) -> None:
        if not self.told:
            self.told = True
            print(f"ttr: compiling {self.what} with numba (first run only; cached on disk afterwards) ...",
                  file=sys.stderr, flush=True)

    def on_end(self, ev: event.Event) -> None:
        pass


@contextmanager
def compile_notice(what: str) -> Iterator[None]:
    """Print ``ttr: compiling <what> ...`` to stderr once if numba compiles a kernel inside the block.

    Args:
        what: what the kernels compute, for the notice.
    """
    with event.install_listener("numba:compile", _FirstCompile(what)):
        yield
