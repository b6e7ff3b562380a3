"""Malformed states never crash the interpolation: NaN gives NaN and 'outside', inf is outside.

Each check runs in a subprocess, so a segmentation fault fails the test instead of the suite.
"""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ttr_core.grid import Grid
from ttr_core.interpolate import (
    PARALLEL_MIN_STATES,
    _serial_kernel,
    grid_arrays,
    interpolate_numpy,
)
from ttr_core.multilinear import KERNELS

SCRIPT = textwrap.dedent("""
    import numpy as np, json, sys
    from ttr_core.problem import TTRProblem
    problem = TTRProblem.from_config({
        "model": {"name": "dubins"}, "grid": {"lower": [-5, -5, "-pi"], "upper": [5, 5, "pi"],
        "shape": SHAPE, "periodic": [2]}, "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
        "solver": {"name": "semi_lagrangian", "settings": {"tol": 1e-3}}})
    phi = problem.solve()
    nan, inf = float("nan"), float("inf")
    rows = [[-5, -5, nan], [nan, 0, 0], [inf, 0, 0], [-inf, 0, 0], [0, 0, inf], [0, 0, -inf], [1, 1, 0]]
    values, outside = phi.evaluate(np.array(rows, dtype=float))
    big = phi.evaluate(np.full((N_BIG, 3), nan))
    print(json.dumps({"values": [None if v != v else float(v) for v in values], "outside": outside.tolist(),
                      "big_nan": bool(np.isnan(big[0]).all()), "big_outside": bool(big[1].all())}))
""")


@pytest.mark.parametrize("shape", [[21, 21, 16], [301, 301, 16]])
def test_nan_and_inf_states_do_not_crash(shape):
    """NaN rows give NaN and outside; +-inf are outside; a finite row is unaffected; no crash on any grid size."""
    import json

    code = SCRIPT.replace("SHAPE", str(shape)).replace("N_BIG", str(2 * PARALLEL_MIN_STATES))
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"rc {result.returncode}: {result.stderr[-1500:]}"
    data = json.loads(result.stdout.strip().splitlines()[-1])
    values, outside = data["values"], data["outside"]
    assert values[0] is None and values[1] is None and values[4] is None and values[5] is None
    assert outside[:6] == [True] * 6 and outside[6] is False
    assert values[2] is not None and values[3] is not None  # clamped to the grid's edge
    assert values[6] is not None and values[6] > 0
    assert data["big_nan"] and data["big_outside"]


@pytest.mark.parametrize("ndim", [2, 3, 4, 5])
def test_threaded_batches_equal_one_serial_call_bit_for_bit(ndim):
    """A batch large enough for threads (split into slices) gives one serial call's values and flags exactly:
    the unrolled kernels (2-4 D) and the general one (5-D); a small batch too."""
    extra = ndim - 2
    grid = Grid(lower=(-1.0, -np.pi) + (-1.0,) * extra, upper=(1.0, np.pi) + (1.0,) * extra,
                shape=(11, 8) + (5,) * extra, periodic=(1,))
    values = np.random.default_rng(0).random(grid.shape)
    n = 3 * PARALLEL_MIN_STATES + 17  # several slices, of unequal length
    states = np.random.default_rng(1).uniform([-1.5, -7] + [-1.5] * extra, [1.5, 7] + [1.5] * extra, (n, ndim))
    states[::97, 0] = np.nan
    expected, flags = np.empty(n), np.empty(n, bool)
    serial = KERNELS[ndim][0] if ndim in KERNELS else _serial_kernel
    serial(values.reshape(-1), *grid_arrays(grid), states, expected, flags)
    got, got_flags = interpolate_numpy(values, grid, states)
    np.testing.assert_array_equal(got, expected)
    np.testing.assert_array_equal(got_flags, flags)
    small, _ = interpolate_numpy(values, grid, states[:3])
    np.testing.assert_array_equal(small, expected[:3])


def test_torch_flags_nan_in_periodic_dimensions():
    """The torch path flags NaN and inf in a periodic dimension as outside, like the numpy kernel."""
    torch = pytest.importorskip("torch")
    from ttr_core.interpolate import interpolate_torch

    grid = Grid(lower=(-1.0, -np.pi), upper=(1.0, np.pi), shape=(5, 8), periodic=(1,))
    values = torch.rand(grid.shape, dtype=torch.float64)
    states = torch.tensor([[0.0, float("nan")], [0.0, float("inf")], [0.2, 0.1]], dtype=torch.float64)
    result, outside = interpolate_torch(values, grid, states)
    assert outside.tolist() == [True, True, False]
    assert torch.isnan(result[0]) and torch.isfinite(result[2])
