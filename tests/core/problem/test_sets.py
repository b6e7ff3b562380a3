"""Tests of ttr_core.problem.sets."""

import numpy as np
import pytest

from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid
from ttr_core.problem.sets import Ball, Box, Complement, Intersection, Union, set_from_dict

GRID = Grid((-5.0, -5.0, 0.0), (5.0, 5.0, 2 * np.pi), (11, 11, 8), periodic=(2,))


def test_ball_signed_distance_is_exact():
    """A ball's signed distance is |s - c| - r."""
    ball = Ball((1.0, 0.0), 0.5)
    np.testing.assert_allclose(ball.signed_distance(np.array([[3.0, 0.0], [1.0, 0.0]])), [1.5, -0.5])


def test_cylinder_ignores_free_dimensions():
    """A ball over dims (0, 1) ignores the heading."""
    cyl = Ball((0.0, 0.0), 1.0, dims=(0, 1))
    assert cyl.contains(np.array([[0.5, 0.0, 3.0]]), GRID).all()


def test_box_interval_wraps_on_periodic_dimension():
    """A heading interval through 0 contains angles near 2 pi and excludes pi."""
    box = Box((-1, -1, 5.9), (1, 1, 0.4), dims=(0, 1, 2))
    inside = box.contains(np.array([[0, 0, 6.1], [0, 0, 0.2], [0, 0, np.pi]]), GRID)
    assert inside.tolist() == [True, True, False]


def test_ball_measures_angles_the_short_way():
    """Angular distance across the seam is the short arc."""
    ball = Ball((0.1,), 0.3, dims=(2,))
    assert ball.contains(np.array([[0.0, 0.0, 2 * np.pi - 0.1]]), GRID).all()


def test_combinators():
    """Union, intersection and complement combine memberships."""
    a, b = Ball((0.0, 0.0), 1.0), Ball((1.5, 0.0), 1.0)
    pts = np.array([[-0.5, 0.0], [0.75, 0.0], [2.2, 0.0], [5.0, 5.0]])
    assert Union((a, b)).contains(pts).tolist() == [True, True, True, False]
    assert Intersection((a, b)).contains(pts).tolist() == [False, True, False, False]
    assert Complement(a).contains(pts).tolist() == [False, False, True, True]


def test_dict_round_trip():
    """set_from_dict inverts to_dict for nested sets."""
    s = Union((Box((0.0,), (1.0,)), Complement(Ball((0.0, 0.0), 2.0))))
    assert set_from_dict(s.to_dict()) == s


def test_unknown_set_type_is_named():
    """An unknown set type names the type and the valid ones."""
    with pytest.raises(ConfigError, match="'sphere'.*ball"):
        set_from_dict({"type": "sphere"})


def test_box_contains_agrees_with_its_signed_distance():
    """Box.contains is exactly signed_distance <= 0, also for an interval that wraps a periodic axis."""
    grid = Grid((-2.0, -2.0, 0.0), (2.0, 2.0, 2 * np.pi), (9, 9, 8), periodic=(2,))
    rng = np.random.default_rng(0)
    states = np.column_stack([rng.uniform(-2, 2, 500), rng.uniform(-2, 2, 500), rng.uniform(0, 2 * np.pi, 500)])
    states[:50, 0] = 0.5  # exactly on a face
    for box in [Box((-0.5, -1.0), (0.5, 1.0), dims=(0, 1)), Box((5.5, -0.5), (0.5, 0.5), dims=(2, 0))]:
        np.testing.assert_array_equal(box.contains(states, grid), box.signed_distance(states, grid) <= 0.0)
    on_face = Box((-0.5, -1.0), (0.5, 1.0), dims=(0, 1)).contains(states[:50])
    np.testing.assert_array_equal(on_face, np.abs(states[:50, 1]) <= 1.0)  # the faces belong to the box


def test_contains_one_agrees_with_contains_on_random_states():
    """The scalar single-state membership (contains_one, membership) equals the batched one for boxes, balls,
    wrapping boxes and combinations."""
    import numpy as np

    from ttr_core.problem.grid import Grid
    from ttr_core.problem.sets import Ball, Box, Complement, Intersection, Union

    grid = Grid((-1.0, -1.0, 0.0), (1.0, 1.0, 2 * np.pi), (5, 5, 8), periodic=(2,))
    sets = [Box((-0.5, -0.2), (0.3, 0.6)), Box((5.9,), (0.4,), dims=(2,)), Ball((0.2, 0.1, 6.0), 0.7),
            Ball((0.0,), 0.3, dims=(1,))]
    sets += [Union(tuple(sets[:2])), Intersection((sets[0], sets[2])), Complement(sets[3])]
    states = np.random.default_rng(0).uniform((-1.2, -1.2, -7.0), (1.2, 1.2, 14.0), size=(500, 3))
    for s in sets:
        batched = s.contains(states, grid)
        assert [s.contains_one(x, grid) for x in states] == batched.tolist(), s
        member = s.membership(grid)
        assert [member(x) for x in states] == batched.tolist(), s
        assert [member(x.tolist()) for x in states] == batched.tolist(), s  # a list of floats is read as is


def test_occupancy_map_walls_are_the_cells_holding_one():
    """An occupancy map's walls: row 0 on top, centred on `center`, inflated; free cells ('g', 0) stay free."""
    from ttr_core.problem.sets import occupancy_boxes, set_from_dict

    walls = occupancy_boxes([[1, 0, "g"], [0, 1, 1]], cell_size=2.0, center=(10.0, 0.0), inflate=0.1)
    # 3 x 2 cells of side 2 around (10, 0): x in [7, 13], y in [-2, 2]; row 0 is y in [0, 2]
    points = np.array([[8.0, 1.0], [10.0, 1.0], [12.0, 1.0], [8.0, -1.0], [10.0, -1.0], [12.0, -1.0], [9.05, 1.0]])
    assert walls.contains(points).tolist() == [True, False, False, False, True, True, True]
    assert set_from_dict({"type": "occupancy", "map": [[1, 0]], "cell_size": 2.0, "center": [10.0, 0.0],
                          "inflate": 0.1}).contains(np.array([[8.5, 0.5], [11.0, 0.5]])).tolist() == [True, False]
    with pytest.raises(ConfigError, match="no wall"):
        occupancy_boxes([[0, 0], [0, "r"]])


def test_a_set_pickles_after_its_membership_test_was_built():
    """The cached one-state test (a closure) is dropped on pickling and rebuilt on use, with the same answers."""
    import pickle

    grid = Grid((-1.0, -np.pi), (1.0, np.pi), (5, 8), periodic=(1,))
    box = Box(lower=(0.0, 3.0), upper=(0.5, -3.0))  # wraps through the seam
    member = box.membership(grid)
    restored = pickle.loads(pickle.dumps(box))
    assert restored == box
    for state in ([0.2, np.pi], [0.2, 0.0], [0.7, -np.pi]):
        assert restored.membership(grid)(np.array(state)) is member(np.array(state))
