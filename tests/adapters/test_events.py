"""The one event dispatch: every EventSpec source has one class, whose one-env and batch paths agree."""

from __future__ import annotations

import pickle
import typing

import numpy as np
import pytest

from ttr_adapters.config import EventSpec
from ttr_adapters.events import SOURCES, EventDetector
from ttr_core import Grid
from ttr_core.problem.sets import Ball

GRID = Grid((-1.0, -1.0), (1.0, 1.0), (11, 11))
STATES = np.random.default_rng(1).uniform(-1.0, 1.0, size=(64, 2))


def hits(env, obs, info):
    return info["hits"] > 0


SPECS = {
    "none": {"source": "none"},
    "terminated": {"source": "terminated"},
    "info": {"source": "info", "key": "is_success"},
    "callable": {"source": "callable", "fn": f"{__name__}:hits"},
    "ttr_goal": {"source": "ttr_goal"},
    "obstacles": {"source": "obstacles"},
}


def test_every_source_of_the_config_has_one_class():
    """The dispatch table names exactly the sources EventSpec accepts."""
    allowed = set(typing.get_args(EventSpec.model_fields["source"].annotation))
    assert set(SOURCES) == allowed == set(SPECS)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_the_one_env_path_equals_the_batch_path_before_and_after_pickling(name):
    """one() per state equals the batch flags, for every source, and a pickled detector gives the same."""
    detector = EventDetector(EventSpec(**SPECS[name]), Ball(center=(0.2, 0.0), radius=0.5), GRID)
    terminated = np.arange(len(STATES)) % 3 == 0
    info = {"is_success": True, "hits": 1}
    batch = detector(None, None, info, STATES, terminated)
    one = np.array([detector.one(None, None, info, s, t) for s, t in zip(STATES, terminated, strict=True)])
    np.testing.assert_array_equal(one, batch)
    restored = pickle.loads(pickle.dumps(detector))
    np.testing.assert_array_equal(restored(None, None, info, STATES, terminated), batch)
    single = restored.single()
    np.testing.assert_array_equal([single(None, None, info, s, t) for s, t in zip(STATES, terminated, strict=True)], one)


def test_terminated_is_not_the_goal_where_the_step_collided():
    """`other` (the collision) removes a terminated step from the goal's flags, on both paths."""
    detector = EventDetector(EventSpec(source="terminated"))
    terminated, collided = np.array([True, True, False]), np.array([False, True, False])
    np.testing.assert_array_equal(detector(None, None, {}, np.zeros((3, 2)), terminated, collided), [True, False, False])
    assert detector.one(None, None, {}, np.zeros(2), True, other=True) is False
    info_goal = EventDetector(EventSpec(source="info", key="ok"))
    assert info_goal.one(None, None, {"ok": True}, np.zeros(2), True, other=True) is True


def test_a_set_source_without_the_set_is_refused_naming_the_field():
    with pytest.raises(ValueError, match="collision_detection.source='obstacles'"):
        EventDetector(EventSpec(source="obstacles"), None, GRID, "collision_detection")


@pytest.mark.parametrize("name", sorted(set(SPECS) - {"callable"}))
def test_per_env_info_dicts_give_the_batch_flags(name):
    """SB3's one info dict per env (and a vector env's columns) give the flags of one dict of arrays."""
    detector = EventDetector(EventSpec(**SPECS[name]), Ball(center=(0.2, 0.0), radius=0.5), GRID)
    terminated = np.arange(len(STATES)) % 3 == 0
    success = np.arange(len(STATES)) % 2 == 0
    infos = [{"is_success": bool(s)} for s in success]
    expected = detector(None, None, {"is_success": success}, STATES, terminated)
    np.testing.assert_array_equal(detector.from_infos(None, infos, STATES, terminated), expected)
    np.testing.assert_array_equal(detector.from_infos(None, [{}] * len(STATES), STATES, terminated,
                                                      columns={"is_success": success}), expected)


def test_a_callable_event_on_per_env_infos_is_refused_naming_the_field():
    detector = EventDetector(EventSpec(**SPECS["callable"]), field="goal_detection")
    with pytest.raises(ValueError, match="goal_detection.source='callable' is not supported on an SB3 VecEnv"):
        detector.from_infos(None, [{}], STATES[:1], np.zeros(1, bool))


@pytest.mark.parametrize("name", sorted(set(SPECS) - {"callable"}))
def test_tensor_extras_give_the_batch_flags(name):
    """rsl-rl's extras tensors give the flags of the numpy batch, as bool tensors."""
    torch = pytest.importorskip("torch")
    detector = EventDetector(EventSpec(**SPECS[name]), Ball(center=(0.2, 0.0), radius=0.5), GRID)
    terminated = np.arange(len(STATES)) % 3 == 0
    success = np.arange(len(STATES)) % 2 == 0
    collided = np.arange(len(STATES)) % 5 == 0
    expected = detector(None, None, {"is_success": success}, STATES, terminated, collided)
    got = detector.from_tensors({"is_success": torch.tensor(success, dtype=torch.float32)}, torch.tensor(STATES),
                                torch.tensor(terminated), torch.tensor(collided))
    assert got.dtype == torch.bool
    np.testing.assert_array_equal(got.numpy(), expected)


def test_a_tensor_env_without_the_info_key_is_refused_naming_it():
    torch = pytest.importorskip("torch")
    detector = EventDetector(EventSpec(source="info", key="is_sucess"), field="goal_detection")
    with pytest.raises(ValueError, match=r"goal_detection.key 'is_sucess' is not in the env's extras \(keys: \['is_success'\]\)"):
        detector.from_tensors({"is_success": torch.zeros(2)}, torch.zeros((2, 2)), torch.zeros(2, dtype=torch.bool))


def test_the_kernel_mode_and_the_own_set_flag_follow_the_source():
    """The compiled rsl-rl step reads `kernel_mode`; the reward function tests its own sets itself."""
    modes = {name: EventDetector(EventSpec(**spec), Ball(center=(0.0, 0.0), radius=0.5), GRID).kernel_mode
             for name, spec in SPECS.items()}
    assert modes == {"none": "none", "terminated": "terminated", "info": "array", "callable": None,
                     "ttr_goal": None, "obstacles": None}
    assert EventDetector(EventSpec(source="ttr_goal"), Ball(center=(0.0, 0.0), radius=0.5), GRID).tests_own_set
    assert not EventDetector(EventSpec(source="obstacles"), Ball(center=(0.0, 0.0), radius=0.5), GRID).tests_own_set
