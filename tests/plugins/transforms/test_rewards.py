"""Tests of the built-in reward transforms against hand-computed values."""

import numpy as np
import pytest

from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import TransitionBatch
from ttr_plugins.transforms.rewards import DistanceReward, SparseReward, TTRShapedReward
from ttr_plugins.transforms.shaping import PotentialShaping


def batch(ttr, goal=None, coll=None, env=None, states=None, **kw):
    n = len(ttr)
    return TransitionBatch(
        np.zeros((n, 3)) if states is None else np.asarray(states, float),
        np.asarray(ttr, float),
        np.zeros(n, bool) if goal is None else np.asarray(goal, bool),
        np.zeros(n, bool) if coll is None else np.asarray(coll, bool),
        np.zeros(n) if env is None else np.asarray(env, float),
        **kw,
    )


def test_ttr_reward_is_paper_eq_approx_r():
    """-phi for intermediate states, +1000 at the goal, -400 on collision."""
    out = TTRShapedReward()(batch([2.0, 3.0, 4.0], goal=[0, 1, 0], coll=[0, 0, 1]))
    assert out.reward.tolist() == [-2.0, 1000.0, -400.0]
    assert out.parts["ttr"].tolist() == [2.0, 3.0, 4.0]


def test_ttr_reward_terms_are_configurable():
    """Scale, cap and event rewards are parameters."""
    t = TTRShapedReward(goal_reward=5.0, collision_reward=-1.0, scale=0.5, cap=3.0)
    assert t(batch([10.0, 1.0, 1.0], goal=[0, 1, 0], coll=[0, 0, 1])).reward.tolist() == [-1.5, 5.0, -1.0]


def test_outside_states_get_outside_value():
    """States outside the TTR grid use outside_value when it is set."""
    t = TTRShapedReward(outside_value=50.0)
    assert t(batch([1.0, 1.0], outside=np.array([False, True]))).reward.tolist() == [-1.0, -50.0]


def test_sparse_keeps_original_reward_in_parts():
    """The sparse reward is 0 between events and records the env reward."""
    out = SparseReward()(batch([9.0], env=[0.25]))
    assert out.reward.tolist() == [0.0] and out.parts["reward_original"].tolist() == [0.25]


def test_distance_wraps_angles_and_weights_them():
    """The angle difference is wrapped and weighted by lambda."""
    t = DistanceReward(target=(4.0, 4.0, 0.75), weights=(1.0, 1.0, 10.0), angle_dims=(2,))
    s = np.array([[4.0, 4.0, 0.75 + 2 * np.pi + 0.1]])
    assert t(batch([0.0], states=s)).reward[0] == pytest.approx(-np.sqrt(10 * 0.01))


def test_distance_scale_multiplies_the_distance_in_both_paths():
    """``scale`` (what fair tuning varies) multiplies -d in the batch and the one-step path alike."""
    from ttr_core.runtime.transform import Transition

    t = DistanceReward(target=(0.0, 0.0), scale=0.5)
    assert t(batch([0.0], states=[[3.0, 4.0]])).reward.tolist() == [-2.5]
    step = Transition(np.array([3.0, 4.0]), 0.0, False, False, 0.0)
    assert t.single(step)[0] == -2.5


def test_distance_needs_target():
    """A distance transform without a target names the field."""
    with pytest.raises(ConfigError, match="target"):
        DistanceReward()


def test_potential_shaping_formula_and_terminal():
    """r_env + gamma Phi(s') - Phi(s), with Phi(terminal) = 0 and no shaping after a reset."""
    t = PotentialShaping()
    b = batch([3.0, 3.0, 3.0], env=[1.0, 1.0, 1.0], prev_ttr=np.array([5.0, 5.0, 5.0]),
              valid_prev=np.array([True, True, False]))
    b.extras["terminated"] = np.array([False, True, False])
    out = t(b, gamma=0.9)
    assert out.reward.tolist() == pytest.approx([1.0 + 0.9 * -3.0 + 5.0, 1.0 + 0.0 + 5.0, 1.0])


@pytest.mark.parametrize(
    "transform",
    [
        SparseReward(),
        TTRShapedReward(scale=0.5, cap=3.0, outside_value=7.0),
        PotentialShaping(scale=2.0, cap=4.0),
        DistanceReward(target=(0.5, -0.5), weights=(1.0, 2.0), angle_dims=(1,)),
    ],
    ids=lambda t: type(t).__name__,
)
def test_single_step_fast_path_matches_batched(transform):
    """Each built-in transform's scalar single() gives its batched __call__'s reward and parts."""
    from ttr_core.runtime.transform import Transition

    rng = np.random.default_rng(7)
    for _ in range(200):
        step = Transition(
            state=rng.uniform(-4, 4, size=2), ttr=float(rng.uniform(0, 6)), reached_goal=bool(rng.random() < 0.2),
            collided=bool(rng.random() < 0.2), env_reward=float(rng.normal()),
            prev_ttr=None if rng.random() < 0.2 else float(rng.uniform(0, 6)), outside=bool(rng.random() < 0.3),
            terminated=bool(rng.random() < 0.3),
        )
        reward, parts = transform.single(step, gamma=0.9)
        batched = transform(step.as_batch(), gamma=0.9)
        assert reward == pytest.approx(float(batched.reward[0]), abs=1e-12)
        assert parts.keys() == batched.parts.keys()
        for name, value in parts.items():
            assert value == pytest.approx(float(np.asarray(batched.parts[name])[0]), abs=1e-12)
