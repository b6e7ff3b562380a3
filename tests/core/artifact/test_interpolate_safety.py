"""Malformed states never crash the interpolation: NaN gives NaN and 'outside', inf is outside.

Each check runs in a subprocess, so a segmentation fault fails the test instead of the suite.
"""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ttr_core.artifact.interpolate import (
    PARALLEL_MIN_STATES,
    _serial_kernel,
    grid_arrays,
    interpolate_numpy,
)
from ttr_core.artifact.multilinear import KERNELS
from ttr_core.problem.grid import Grid

SCRIPT = textwrap.dedent("""
    import numpy as np, json, sys
    from ttr_core.pipeline import TTRProblem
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
    from ttr_core.artifact.interpolate import interpolate_torch

    grid = Grid(lower=(-1.0, -np.pi), upper=(1.0, np.pi), shape=(5, 8), periodic=(1,))
    values = torch.rand(grid.shape, dtype=torch.float64)
    states = torch.tensor([[0.0, float("nan")], [0.0, float("inf")], [0.2, 0.1]], dtype=torch.float64)
    result, outside = interpolate_torch(values, grid, states)
    assert outside.tolist() == [True, True, False]
    assert torch.isnan(result[0]) and torch.isfinite(result[2])


HUGE_HEADINGS = """
import json, sys
import numpy as np
from ttr_core import Grid, TTRFunction
shape = tuple(int(v) for v in sys.argv[1].split("x"))
grid = Grid((-1.0, -1.0, -np.pi), (1.0, 1.0, np.pi), shape, periodic=(2,))
ttr = TTRFunction(np.random.default_rng(0).random(grid.shape), grid)
huge = [1e308, -1e308, 1e300, 1e20, np.inf, -np.inf, np.nan]
states = np.array([[0.1, 0.2, h] for h in huge] * (int(sys.argv[2]) // len(huge) + 1))[: int(sys.argv[2])]
phi, outside = ttr.evaluate(states)
ones = [ttr.evaluate_one(s) for s in states[: len(huge)]]
moderate = [float(ttr(np.array([0.1, 0.2, a]))) for a in (1e6, np.mod(1e6 + np.pi, 2 * np.pi) - np.pi)]
print(json.dumps({"nan": bool(np.isnan(phi).all()), "outside": bool(outside.all()),
                  "ones": [[bool(np.isnan(v)), bool(o)] for v, o in ones], "moderate": moderate}))
"""


@pytest.mark.parametrize(("shape", "count"), [("301x301x16", 7), ("301x301x16", 20000), ("9x9x8", 7)])
def test_a_huge_periodic_coordinate_is_unreadable_not_a_crash(shape, count):
    """Issue 30's reproducer: a heading of 1e308 on a 301x301x16 grid segfaulted ((x - lower) / spacing overflowed
    and the wrap turned it into a garbage index); on small grids it read a valid cell. Now it is NaN and outside,
    in the batched (serial and threaded) and the one-state paths, while a merely large angle still wraps."""
    import json
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-c", HUGE_HEADINGS, shape, str(count)], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, f"the process died ({run.returncode}): {run.stderr[-2000:]}"
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["nan"] and result["outside"]
    assert result["ones"] == [[True, True]] * 7
    assert result["moderate"][0] == pytest.approx(result["moderate"][1], abs=1e-6)
