"""Tests of ttr_core.problem.grid."""

import numpy as np
import pytest

from ttr_core.errors import InvalidGridError, StateShapeError
from ttr_core.problem.grid import Grid


def test_spacing_excludes_periodic_endpoint():
    """A periodic dimension's spacing divides the period by the point count."""
    g = Grid((0.0, 0.0), (1.0, 2 * np.pi), (11, 8), periodic=(1,))
    assert g.spacing == pytest.approx((0.1, 2 * np.pi / 8))
    assert g.axes[1][-1] < 2 * np.pi


def test_index_state_round_trip():
    """index_to_state and state_to_index are inverse on grid points."""
    g = Grid((-1.0, 0.0, 0.0), (1.0, 1.0, 2 * np.pi), (5, 3, 4), periodic=(2,))
    idx = np.array([[0, 0, 0], [4, 2, 3], [2, 1, 1]])
    np.testing.assert_array_equal(g.state_to_index(g.index_to_state(idx)), idx)


def test_state_to_index_wraps_periodic():
    """A state one period away maps to the same index."""
    g = Grid((0.0,), (2 * np.pi,), (8,), periodic=(0,))
    assert g.state_to_index(np.array([[2 * np.pi + g.spacing[0]]]))[0, 0] == 1


def test_states_enumerate_in_c_order():
    """states() lists every point, last dimension fastest."""
    g = Grid((0.0, 0.0), (1.0, 1.0), (2, 3))
    s = g.states()
    assert s.shape == (6, 2)
    np.testing.assert_allclose(s[1], [0.0, 0.5])


@pytest.mark.parametrize(
    ("lower", "upper", "shape", "message"),
    [
        ((0.0,), (1.0,), (1,), "at least 2 points"),
        ((0.0,), (1.0,), (0,), "at least 2 points"),
        ((1.0,), (1.0,), (5,), "lower < upper"),
        ((2.0,), (1.0,), (5,), "lower=2.0, upper=1.0"),
        ((0.0, 0.0), (1.0,), (5, 5), "same length"),
    ],
)
def test_bad_grids_raise_clear_errors(lower, upper, shape, message):
    """Malformed grids raise InvalidGridError naming the problem."""
    with pytest.raises(InvalidGridError, match=message):
        Grid(lower, upper, shape)


def test_wrong_width_states_raise():
    """A state batch of the wrong width raises StateShapeError with both shapes."""
    g = Grid((0.0, 0.0), (1.0, 1.0), (3, 3))
    with pytest.raises(StateShapeError, match=r"\(N, 2\).*\(4, 3\)"):
        g.state_to_index(np.zeros((4, 3)))
