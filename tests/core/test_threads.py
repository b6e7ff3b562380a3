"""ttr_core.threads: row slices in threads cover every row once, re-raise errors, and survive a fork."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ttr_core.threads import run_rows, worker_count


@pytest.mark.parametrize("n_rows, min_rows", [(0, 4), (3, 4), (10, 2), (10_001, 1000), (7, 1)])
def test_slices_cover_every_row_exactly_once(n_rows, min_rows):
    """The slices are consecutive, disjoint and cover range(n_rows); at most one per CPU."""
    counts = np.zeros(n_rows, dtype=int)
    slices = []

    def call(a, b):
        slices.append((a, b))
        counts[a:b] += 1

    run_rows(n_rows, call, min_rows=min_rows)
    assert (counts == 1).all()
    assert 1 <= len(slices) <= max(1, worker_count())
    assert sorted(slices)[0][0] == 0 and sorted(slices)[-1][1] == n_rows


def test_an_error_in_a_slice_is_raised_in_the_caller():
    """A kernel error in any slice reaches the caller."""
    def call(a, b):
        if b == 100:
            raise ValueError("bad rows")

    with pytest.raises(ValueError, match="bad rows"):
        run_rows(100, call, min_rows=10)


FORK = textwrap.dedent("""
    import os, numpy as np
    from ttr_core import Grid, TTRFunction
    grid = Grid((-5, -5, 0), (5, 5, 6.28), (41, 41, 16), periodic=(2,))
    ttr = TTRFunction(np.random.default_rng(0).random(grid.shape), grid)
    states = np.random.default_rng(1).uniform(grid.lower, grid.upper, (20_000, 3))
    expected = ttr(states)
    pid = os.fork()
    if pid == 0:  # the child runs a threaded batch after the parent did
        os._exit(0 if np.array_equal(ttr(states), expected) else 3)
    _, status = os.waitpid(pid, 0)
    print("child", os.waitstatus_to_exitcode(status))
""")


@pytest.mark.skipif(not hasattr(__import__("os"), "fork"), reason="needs os.fork")
def test_a_forked_child_runs_a_large_batch_after_the_parent_did():
    """After the parent ran a threaded batch, a forked child runs one too and gets the same values (with
    numba's OpenMP parfor kernels the child was killed)."""
    result = subprocess.run([sys.executable, "-c", FORK], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-1500:]
    assert result.stdout.strip().splitlines()[-1] == "child 0", result.stdout + result.stderr[-1500:]


def test_numba_num_threads_caps_the_slices(monkeypatch):
    """NUMBA_NUM_THREADS=1 (numba.config) runs every batch in the calling thread, as one slice."""
    import numba

    monkeypatch.setattr(numba.config, "NUMBA_NUM_THREADS", 1)
    assert worker_count() == 1
    slices = []
    run_rows(100_000, lambda a, b: slices.append((a, b)), min_rows=10)
    assert slices == [(0, 100_000)]
