"""A transform's step function (the single-env wrapper's path) gives single()'s reward and parts, bit for bit."""

import math

import numpy as np
import pytest

from ttr_core.runtime.transform import RewardOutput, RewardTransform, Transition
from ttr_plugins.transforms.rewards import DistanceReward, EnvReward, SparseReward, TTRShapedReward
from ttr_plugins.transforms.shaping import (
    DistancePotentialShaping,
    DistanceProgressReward,
    PotentialShaping,
    TTRProgressReward,
)

TRANSFORMS = [
    SparseReward(), SparseReward(goal_reward=3.0, collision_reward=-2.0), EnvReward(),
    TTRShapedReward(scale=0.5, cap=3.0, outside_value=7.0), TTRShapedReward(),
    PotentialShaping(scale=2.0, cap=4.0), PotentialShaping(scale=0.5, goal_reward=None, collision_reward=None),
    TTRProgressReward(scale=10.0, dt=0.1), TTRProgressReward(scale=3.0, cap=5.0, goal_reward=None),
    DistanceReward(target=(0.5, -0.5), weights=(1.0, 2.0), angle_dims=(1,)),
    DistancePotentialShaping(target=(0.5, -0.5), scale=2.0), DistanceProgressReward(target=(0.0, 1.0), scale=4.0),
]


def _steps(rng, n=300):
    """``n`` random consecutive steps of one env: each step's previous state is the last step's state."""
    prev_state, prev_ttr = rng.uniform(-4, 4, size=2), float(rng.uniform(0, 6))
    for _ in range(n):
        if rng.random() < 0.1:  # a reset: a new array, not the last step's
            prev_state, prev_ttr = rng.uniform(-4, 4, size=2), float(rng.uniform(0, 6))
        step = Transition(rng.uniform(-4, 4, size=2), float(rng.uniform(0, 6)), bool(rng.random() < 0.2),
                          bool(rng.random() < 0.2), float(rng.normal()), prev_ttr, bool(rng.random() < 0.3),
                          bool(rng.random() < 0.3), prev_state)
        yield step
        prev_state, prev_ttr = step.state, step.ttr


def _call(function, step):
    return function(step.state, step.prev_state, step.ttr, step.prev_ttr, step.reached_goal, step.collided,
                    step.terminated, step.outside, step.env_reward)


def _same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


@pytest.mark.parametrize("transform", TRANSFORMS, ids=lambda t: type(t).__name__)
def test_step_function_equals_single_bit_for_bit(transform):
    """Every built-in transform: the same reward and parts as single(), keyed 'ttr/<part>', with 'ttr/ttr'."""
    function = transform.step_function(0.9, "ttr/")
    for step in _steps(np.random.default_rng(3)):
        reward, parts = _call(function, step)
        expected, expected_parts = transform.single(step, gamma=0.9)
        expected_parts.setdefault("ttr", step.ttr)
        assert _same(reward, expected)
        assert list(parts) == [f"ttr/{name}" for name in expected_parts]
        assert all(_same(parts[f"ttr/{name}"], value) for name, value in expected_parts.items())


@pytest.mark.parametrize("transform", TRANSFORMS[:8], ids=lambda t: type(t).__name__)
def test_the_numbers_are_constants_in_the_code(transform):
    """A formula transform's step function reads no parameter by name: its numbers and gamma are in the code."""
    function = transform.step_function(0.97)
    names = set(function.__code__.co_varnames) | set(function.__code__.co_names)
    assert not names & {"scale", "cap", "bound", "goal_reward", "collision_reward", "x_gamma", "x_valid_prev"}
    assert function.__code__.co_argcount == 9


def test_the_default_step_function_of_a_users_transform_calls_its_single():
    """A transform with __call__ alone (a user's plugin) gets a step function from the base class."""

    class Halved(RewardTransform):
        name = "halved"

        def __call__(self, batch, gamma=1.0):
            return RewardOutput(-0.5 * np.asarray(batch.ttr), {"half": 0.5 * np.asarray(batch.ttr)})

    reward, parts = Halved().step_function(0.9, "ttr/")(np.zeros(2), np.zeros(2), 3.0, 4.0, False, False, False,
                                                         False, 0.0)
    assert reward == -1.5 and parts == {"ttr/half": 1.5, "ttr/ttr": 3.0}


def test_the_distance_of_the_previous_state_is_not_recomputed():
    """The last step's state is the next step's previous one: its distance is kept, not computed again."""
    calls = []

    class Counted(DistanceProgressReward):
        def distance_one(self, state):
            calls.append(state)
            return super().distance_one(state)

    function = Counted(target=(0.0, 0.0), scale=1.0).step_function()
    a, b, c = np.array([3.0, 4.0]), np.array([0.0, 1.0]), np.array([0.0, 2.0])
    assert _call(function, Transition(b, 1.0, False, False, 0.0, 2.0, prev_state=a))[0] == 4.0  # 5 - 1
    assert _call(function, Transition(c, 1.0, False, False, 0.0, 1.0, prev_state=b))[0] == -1.0  # 1 - 2
    assert len(calls) == 3  # a, b, c: b once
    assert _call(function, Transition(c, 1.0, False, False, 0.0, 1.0, prev_state=np.array([0.0, 1.0])))[0] == -1.0
    assert len(calls) == 5  # an equal but new array (a reset) is computed
