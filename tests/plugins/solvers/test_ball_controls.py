"""The default control sample of a ball control set: the sphere, from at most BALL_SAMPLE_POINTS grid points."""

import numpy as np
import pytest

from ttr_core import Grid
from ttr_core.plugins.registry import get_registry
from ttr_core.problem.dynamics import BALL_SAMPLE_POINTS, control_points
from ttr_core.problem.sets.shapes import Ball
from ttr_plugins.models.simple import Isotropic
from ttr_plugins.solvers.sampled_dynamics import control_set_samples


@pytest.mark.parametrize(("dim", "points"), [(1, 11), (2, 11), (3, 11), (4, 7), (5, 3), (7, 3), (8, 11), (12, 11)])
def test_the_default_keeps_the_models_points_within_the_budget(dim, points):
    """11 per control up to 3 controls (as before), then the most odd number whose grid stays within 7^4 points
    (odd: the axes' own directions stay in the sample); where even 3 exceed it (8 controls on), the model's own 11,
    which the sample-size check then refuses by name (tests/reliability/test_config_values.py)."""
    model = Isotropic(dim=dim, max_speed=1.0)
    assert control_points(model, None) == points and points % 2 == 1
    assert points**dim <= BALL_SAMPLE_POINTS or 3**dim > BALL_SAMPLE_POINTS and points == 11
    assert points == 11 or (points + 2) ** dim > BALL_SAMPLE_POINTS
    assert control_points(model, 8) == 8  # the solver's setting wins


def test_the_4d_default_samples_the_sphere_with_a_sixth_of_the_old_directions():
    """In 4-D the old default (11 per control) mapped 13,857 controls onto the sphere; the new one 2,241: the
    centre and 2,240 directions on the sphere of radius max_speed, the 8 axis directions among them."""
    model = Isotropic(dim=4, max_speed=2.0)
    default, old = control_set_samples(model, None), control_set_samples(model, 11)
    assert len(old) == 13_857 and len(default) == 2_241
    norms = np.linalg.norm(default, axis=1)
    assert (norms == 0).sum() == 1
    np.testing.assert_allclose(norms[norms > 0], 2.0)
    axes = np.vstack([2.0 * np.eye(4), -2.0 * np.eye(4)])
    assert all(np.isclose(default, axis).all(axis=1).any() for axis in axes)


def test_semi_lagrangian_with_the_default_sample_matches_the_closed_form_in_4d():
    """ds/dt = a, |a| <= 1, to a ball of radius 0.25 around (0.3, ...): phi = max(|s - c| - r, 0). On 7^4 cells (a
    coarse grid: about 13 % mean error whatever the sample) with the default sample, the solve uses 2,241 controls
    and is never faster than the model (the sample's directions can only slow it)."""
    dim, centre, radius = 4, np.full(4, 0.3), 0.25
    grid = Grid((-1.0,) * dim, (1.0,) * dim, (7,) * dim)
    phi = get_registry().solver("semi_lagrangian")().solve(Isotropic(dim=dim, max_speed=1.0), grid,
                                                            Ball(centre, radius))
    assert phi.metadata["solve_stats"]["controls"] == 2_241
    exact = np.maximum(np.linalg.norm(grid.states() - centre, axis=1) - radius, 0.0).reshape(grid.shape)
    error = np.asarray(phi.values) - exact
    assert np.abs(error).mean() / exact.mean() < 0.2
    assert error.min() > -0.05


def test_the_4d_default_covers_every_direction_within_a_few_percent_of_full_speed():
    """For 20,000 random unit directions g, the best sampled control's speed along g (max of g . a over the sample)
    is at least 0.96 of max_speed, 0.99 on average; the old default's 13,856 directions reach 0.98 and 0.997."""
    directions = np.random.default_rng(0).normal(size=(20_000, 4))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)

    def along(points):
        sample = control_set_samples(Isotropic(dim=4, max_speed=1.0), points)
        return (directions @ sample.T).max(axis=1)

    default, old = along(None), along(11)
    assert default.min() > 0.96 and default.mean() > 0.99
    assert old.min() > 0.98 and old.mean() > 0.997 and old.min() > default.min()
