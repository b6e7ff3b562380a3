"""Tests of the TTR artifact: interpolation, policies and persistence."""

import numpy as np
import pytest

from ttr_core.artifact.load import load_ttr
from ttr_core.artifact.ttr import TTRFunction
from ttr_core.errors import CacheError, StateShapeError
from ttr_core.problem.grid import Grid

SEED = 42


def linear_ttr(periodic=()):
    grid = Grid((-1.0, 0.0, -2.0), (1.0, 2.0, 2.0), (5, 7, 9), periodic=periodic)
    s = grid.states()
    values = (1.5 + 2.0 * s[:, 0] - 0.5 * s[:, 1] + 0.25 * s[:, 2]).reshape(grid.shape)
    return grid, TTRFunction(values, grid)


def test_linear_functions_are_reproduced_exactly():
    """Multilinear interpolation is exact for a linear function."""
    grid, ttr = linear_ttr()
    rng = np.random.default_rng(SEED)
    pts = rng.uniform(grid.lower, grid.upper, size=(500, 3))
    expected = 1.5 + 2.0 * pts[:, 0] - 0.5 * pts[:, 1] + 0.25 * pts[:, 2]
    np.testing.assert_allclose(ttr(pts), expected, atol=1e-12)


def test_periodic_dimension_wraps():
    """A state shifted by one period evaluates identically, including across the seam."""
    grid = Grid((0.0,), (2 * np.pi,), (16,), periodic=(0,))
    values = np.cos(grid.axes[0])
    ttr = TTRFunction(values, grid)
    pts = np.array([[0.3], [2 * np.pi - 0.1], [6.2]])
    np.testing.assert_allclose(ttr(pts + 2 * np.pi), ttr(pts), atol=1e-12)
    # across the seam: halfway between the last point and the first (= 2 pi)
    mid = (grid.axes[0][-1] + 2 * np.pi) / 2
    assert ttr(np.array([[mid]]))[0] == pytest.approx((values[-1] + values[0]) / 2)


def test_outside_states_are_clamped_and_flagged():
    """States beyond the grid take the boundary value and are flagged."""
    grid, ttr = linear_ttr()
    values, outside = ttr.evaluate(np.array([[5.0, 1.0, 0.0], [0.0, 1.0, 0.0]]))
    assert outside.tolist() == [True, False]
    assert values[0] == pytest.approx(ttr(np.array([[1.0, 1.0, 0.0]]))[0])


@pytest.mark.parametrize(("policy", "check"), [("nan", np.isnan), ("cap", lambda v: v == 7.0)])
def test_outside_policies(policy, check):
    """The 'nan' and 'cap' policies replace out-of-grid values."""
    grid, ttr = linear_ttr()
    ttr = ttr.with_policy(outside=policy, unreachable_value=7.0)
    assert check(ttr(np.array([[5.0, 1.0, 0.0]]))[0])


def test_raise_policy():
    """The 'raise' policy names the offending row."""
    grid, ttr = linear_ttr()
    with pytest.raises(StateShapeError, match="row 1"):
        ttr.with_policy(outside="raise")(np.array([[0.0, 1.0, 0.0], [9.0, 1.0, 0.0]]))


def test_unreachable_cells_are_capped():
    """+inf cells are replaced by the cap, by default the largest finite value; the first
    unreachable node next to a reachable one reads that neighbour instead (no blend with the cap)."""
    grid = Grid((0.0,), (4.0,), (5,))
    ttr = TTRFunction(np.array([0.0, 1.0, np.inf, np.inf, np.inf]), grid)
    assert ttr(np.array([[4.0]]))[0] == 1.0
    capped = ttr.with_policy(unreachable_value=50.0)
    assert capped(np.array([[1.5]]))[0] == pytest.approx(1.0)  # between reachable 1.0 and the boundary node
    assert capped(np.array([[2.5]]))[0] == pytest.approx(25.5)  # inside: boundary node 1.0, then the cap
    assert capped(np.array([[3.5]]))[0] == 50.0
    assert np.isinf(ttr.values[2])  # the stored values keep their +inf


def test_boundary_fill_wraps_periodic_axes():
    """On a periodic axis the boundary node's neighbour across the wrap counts."""
    grid = Grid((0.0,), (4.0,), (4,), periodic=(0,))
    ttr = TTRFunction(np.array([np.inf, np.inf, np.inf, 2.0]), grid, unreachable_value=9.0)
    # node 0 neighbours node 3 across the wrap; node 1 has no reachable neighbour
    assert ttr(np.array([[0.0], [1.0], [2.0]])).tolist() == [2.0, 9.0, 2.0]


def test_single_state_gives_float():
    """A 1-D state gives a Python float."""
    _, ttr = linear_ttr()
    assert isinstance(ttr(np.array([0.0, 1.0, 0.0])), float)


def test_wrong_width_raises():
    """A batch of the wrong width raises StateShapeError with the expected width."""
    _, ttr = linear_ttr()
    with pytest.raises(StateShapeError, match=r"\(N, 3\).*\(2, 2\)"):
        ttr(np.zeros((2, 2)))


def test_torch_matches_numpy():
    """torch and numpy batches give the same values and flags."""
    torch = pytest.importorskip("torch")
    grid, ttr = linear_ttr(periodic=(2,))
    rng = np.random.default_rng(SEED)
    pts = rng.uniform(np.array(grid.lower) - 0.5, np.array(grid.upper) + 0.5, size=(300, 3))
    v_np, o_np = ttr.evaluate(pts)
    v_t, o_t = ttr.evaluate(torch.as_tensor(pts))
    assert isinstance(v_t, torch.Tensor)
    np.testing.assert_allclose(v_t.numpy(), v_np, atol=1e-12)
    np.testing.assert_array_equal(o_t.numpy(), o_np)


def test_save_load_round_trip(tmp_path):
    """A saved artifact loads with identical values, grid and hash."""
    grid, ttr = linear_ttr()
    ttr.metadata["model"] = {"name": "test"}
    ttr = TTRFunction(ttr.values, grid, ttr.metadata)
    loaded = load_ttr(ttr.save(tmp_path / "a.npz"))
    np.testing.assert_array_equal(loaded.values, ttr.values)
    assert loaded.grid == grid and loaded.content_hash == ttr.content_hash


def test_truncated_file_is_rejected(tmp_path):
    """A truncated file raises CacheError naming the file."""
    _, ttr = linear_ttr()
    path = ttr.save(tmp_path / "a.npz")
    path.write_bytes(path.read_bytes()[:100])
    with pytest.raises(CacheError, match="a.npz"):
        load_ttr(path)


def test_tampered_values_fail_hash(tmp_path):
    """Values changed after saving fail the content-hash check."""
    import json

    _, ttr = linear_ttr()
    path = tmp_path / "a.npz"
    meta = dict(ttr.metadata)
    np.savez(path, metadata=np.array(json.dumps(meta)), values=ttr.values + 1.0)
    with pytest.raises(CacheError, match="content-hash"):
        load_ttr(path)


def test_non_float64_values_rejected():
    """Values of another dtype are refused."""
    grid = Grid((0.0,), (1.0,), (3,))
    with pytest.raises(CacheError, match="float64"):
        TTRFunction(np.zeros(3, dtype=np.float32), grid)


def test_one_state_may_be_any_view_or_sequence():
    """evaluate_one takes a strided view, a float32 array or a list, and gives the batched value."""
    grid = Grid((-1.0, -1.0), (1.0, 1.0), (11, 11))
    phi = TTRFunction(np.random.default_rng(0).random(grid.shape), grid)
    expected = phi(np.array([[0.1, 0.2]]))[0]
    for state in (np.array([0.1, 9.0, 0.2, 9.0])[::2], np.array([0.1, 0.2], np.float32), [0.1, 0.2]):
        value, outside = phi.evaluate_one(state)
        assert value == pytest.approx(expected, abs=1e-7)
        assert not outside


@pytest.mark.parametrize("ndim", [1, 3, 5])  # 2 and 4: tests/core/artifact/test_multilinear.py
def test_one_state_equals_the_batch_in_every_dimension(ndim):
    """evaluate_one (the unrolled kernel for 3 dimensions, the general one for 1 and 5) gives the batch's bits."""
    grid = Grid((-1.0,) * ndim, (1.0,) * ndim, (6,) * ndim, periodic=(ndim - 1,))
    phi = TTRFunction(np.random.default_rng(ndim).random(grid.shape), grid)
    states = np.random.default_rng(9).uniform(-1.3, 1.3, size=(40, ndim))
    states[0, 0] = np.nan
    batch, batch_outside = phi.evaluate(states)
    one = [phi.evaluate_one(state) for state in states]
    np.testing.assert_array_equal([value for value, _ in one], batch)
    np.testing.assert_array_equal([flag for _, flag in one], batch_outside)
