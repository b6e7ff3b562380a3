"""The shaping transforms' goal and collision rules, and the progress bound (ttr_plugins.transforms.shaping)."""

import dataclasses

import numpy as np
import pytest

from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import Transition, TransitionBatch
from ttr_plugins.transforms.shaping import (
    DistancePotentialShaping,
    DistanceProgressReward,
    PotentialShaping,
    TTRProgressReward,
)

SHAPING = [PotentialShaping(scale=10.0), TTRProgressReward(scale=10.0),
           DistancePotentialShaping(target=(0.0,), scale=10.0), DistanceProgressReward(target=(0.0,), scale=10.0)]


def steps(goal=(False, False, False), collided=(False, False, False), env=(0.0, 0.0, 0.0)):
    """Three transitions from phi = d = 9 to phi = d = 8, terminated where an event happened."""
    n = len(goal)
    return TransitionBatch(np.full((n, 1), 8.0), np.full(n, 8.0), np.array(goal), np.array(collided),
                           np.array(env, float), prev_ttr=np.full(n, 9.0), prev_states=np.full((n, 1), 9.0),
                           valid_prev=np.ones(n, bool), extras={"terminated": np.array(goal) | np.array(collided)})


def one(batch, i):
    return Transition(batch.states[i], float(batch.ttr[i]), bool(batch.reached_goal[i]), bool(batch.collided[i]),
                      float(batch.env_reward[i]), prev_ttr=float(batch.prev_ttr[i]), prev_state=batch.prev_states[i],
                      terminated=bool(batch.extras["terminated"][i]))


@pytest.mark.parametrize("transform", SHAPING, ids=lambda t: t.name)
def test_a_collision_is_never_free_and_pays_no_shaping(transform):
    """An env with no collision penalty of its own (env reward 0): the collision step earns -400 alone."""
    batch = steps(collided=(True, False, False))
    reward = transform(batch, gamma=0.99).reward
    assert reward[0] == -400.0 and reward[1] > 0  # the other steps keep their shaping
    assert [transform.single(one(batch, i), gamma=0.99)[0] for i in range(3)] == pytest.approx(reward.tolist())


@pytest.mark.parametrize("transform", SHAPING, ids=lambda t: t.name)
def test_collision_reward_null_keeps_the_env_reward_and_the_shaping(transform):
    kept = dataclasses.replace(transform, collision_reward=None)
    batch = steps(collided=(True, False, False), env=(-7.0, 0.0, 0.0))
    out = kept(batch, gamma=0.99)
    term = out.parts.get("shaping", out.parts.get("progress"))
    assert out.reward[0] == pytest.approx(-7.0 + term[0])  # the env's -7 plus the shaping term, as before


@pytest.mark.parametrize("transform", SHAPING, ids=lambda t: t.name)
def test_goal_reward_replaces_the_env_reward_on_the_goal_step(transform):
    with_goal = dataclasses.replace(transform, goal_reward=1000.0)
    batch = steps(goal=(True, False, False), env=(1.0, 1.0, 1.0))
    reward = with_goal(batch, gamma=1.0).reward
    default = transform(batch, gamma=1.0).reward
    assert reward[0] - default[0] == pytest.approx(1000.0 - 1.0)  # the env's 1 replaced, the shaping kept
    assert reward[1] == default[1]
    assert with_goal.single(one(batch, 0), gamma=1.0)[0] == pytest.approx(float(reward[0]))


def test_the_discounted_potential_no_longer_pays_for_crashing_far_from_the_goal():
    """Phi(s') = 0 at termination made a crash pay scale * phi(s); now the crash earns the collision reward."""
    far = TransitionBatch(np.zeros((1, 1)), np.array([20.0]), np.zeros(1, bool), np.ones(1, bool), np.zeros(1),
                          prev_ttr=np.array([20.0]), valid_prev=np.ones(1, bool), extras={"terminated": np.ones(1, bool)})
    assert PotentialShaping(scale=100.0)(far, gamma=0.99).reward.tolist() == [-400.0]
    old = PotentialShaping(scale=100.0, collision_reward=None)(far, gamma=0.99).reward.tolist()
    assert old == [2000.0]  # what it paid before: scale * phi(s)


def test_progress_gains_at_most_the_time_that_passed_with_a_margin():
    """dt = 0.1 s per step, margin 0.5: a step that takes 3 s of TTR off (an artefact) gains 0.15 s worth."""
    transform = TTRProgressReward(scale=100.0, dt=0.1, margin=0.5)
    jump = TransitionBatch(np.zeros((3, 1)), np.array([5.0, 7.95, 9.5]), np.zeros(3, bool), np.zeros(3, bool),
                           np.zeros(3), prev_ttr=np.array([8.0, 8.0, 9.0]), valid_prev=np.ones(3, bool))
    reward = transform(jump).reward
    np.testing.assert_allclose(reward, [15.0, 5.0, -50.0])  # bounded gain, a normal gain, a loss unbounded
    for i, expected in enumerate([15.0, 5.0, -50.0]):
        step = Transition(np.zeros(1), float(jump.ttr[i]), False, False, 0.0, prev_ttr=float(jump.prev_ttr[i]))
        assert transform.single(step)[0] == pytest.approx(expected)


@pytest.mark.parametrize(("params", "field"), [({"dt": 0}, "transform.params.dt"), ({"dt": "fast"}, "transform.params.dt"),
                                               ({"dt": 0.1, "margin": -1}, "transform.params.margin")])
def test_a_bad_progress_bound_is_a_config_error(params, field):
    with pytest.raises(ConfigError) as caught:
        TTRProgressReward(**params)
    assert caught.value.field == field
