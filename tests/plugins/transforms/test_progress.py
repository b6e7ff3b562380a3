"""Progress and potential transforms: telescoping sums and what standing still earns."""

import numpy as np
import pytest

from ttr_core.runtime.transform import TransitionBatch
from ttr_plugins.transforms.shaping import (
    DistancePotentialShaping,
    DistanceProgressReward,
    PotentialShaping,
    TTRProgressReward,
)


def _batch(values, prev, states=None, prev_states=None, terminated=False):
    n = len(values)
    return TransitionBatch(
        np.zeros((n, 1)) if states is None else states, np.asarray(values, float), np.zeros(n, bool), np.zeros(n, bool),
        np.zeros(n), prev_states=prev_states, prev_ttr=np.asarray(prev, float), valid_prev=np.ones(n, bool),
        extras={"terminated": np.full(n, terminated)},
    )  # fmt: skip


def test_ttr_progress_telescopes_to_the_ttr_taken_off():
    """Summed over a trajectory, progress equals scale * (phi(s_0) - phi(s_T)), whatever gamma."""
    phis = np.array([9.0, 8.7, 8.9, 7.5, 6.0, 6.0, 2.5])
    transform = TTRProgressReward(scale=4.0)
    total = sum(float(transform(_batch([phis[t + 1]], [phis[t]]), gamma=0.9).reward[0]) for t in range(len(phis) - 1))
    assert total == pytest.approx(4.0 * (phis[0] - phis[-1]))


def test_standing_still_earns_nothing_with_progress_but_pays_with_discounted_potential():
    """At a fixed state, progress gives 0 and discounted potential shaping gives scale (1 - gamma) phi > 0."""
    still = _batch([10.0], [10.0])
    assert float(TTRProgressReward(scale=2.0)(still, gamma=0.99).reward[0]) == 0.0
    assert float(PotentialShaping(scale=2.0)(still, gamma=0.99).reward[0]) == pytest.approx(2.0 * 0.01 * 10.0)


def test_distance_progress_telescopes():
    """Summed over a trajectory, distance progress equals scale * (d(s_0) - d(s_T))."""
    xs = np.array([[3.0, 4.0], [3.0, 3.0], [1.0, 1.0], [0.0, 0.5]])
    transform = DistanceProgressReward(target=(0.0, 0.0), scale=2.0)
    total = sum(float(transform(_batch([0.0], [0.0], xs[t + 1:t + 2], xs[t:t + 1])).reward[0]) for t in range(3))
    assert total == pytest.approx(2.0 * (5.0 - 0.5))


def test_distance_potential_gives_back_the_start_potential_at_termination():
    """With gamma = 1 and Phi = 0 at termination, distance potential shaping sums to scale * d(s_0)."""
    xs = np.array([[3.0, 4.0], [2.0, 2.0], [1.0, 0.0]])
    transform = DistancePotentialShaping(target=(0.0, 0.0), scale=3.0)
    total = 0.0
    for t in range(2):
        batch = _batch([0.0], [0.0], xs[t + 1:t + 2], xs[t:t + 1], terminated=(t == 1))
        total += float(transform(batch, gamma=1.0).reward[0])
    assert total == pytest.approx(3.0 * 5.0)


def test_a_collision_step_carries_no_progress_term():
    """On a step that collided, progress rewards give the env's reward alone, not scale * (phi - cap)."""
    batch = _batch([25.0], [6.0])
    batch.collided = np.array([True])
    batch.env_reward = np.array([-400.0])
    assert float(TTRProgressReward(scale=100.0)(batch).reward[0]) == -400.0
    dist = DistanceProgressReward(target=(0.0,), scale=100.0)
    moved = _batch([0.0], [0.0], np.array([[3.0]]), np.array([[1.0]]))
    moved.collided, moved.env_reward = np.array([True]), np.array([-400.0])
    assert float(dist(moved).reward[0]) == -400.0
