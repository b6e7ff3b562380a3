"""The single-env step's functions, picked once per config, agree with the general path they replace."""

import pickle

import gymnasium as gym
import numpy as np
import pytest

import ttr_tasks  # noqa: F401
from ttr_adapters.config import EventSpec, StateSpec
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import StateExtractor
from ttr_adapters.gymnasium import TTRReward
from ttr_core import Grid, TTRFunction
from ttr_core.errors import StateShapeError
from ttr_core.problem.sets import Ball, Box


class Robot:
    """An env-like object whose state is a buffer it changes in place."""

    def __init__(self) -> None:
        self.state = np.array([0.25, -0.5])
        self.unwrapped = self

    def pose(self) -> np.ndarray:
        return self.state


def robot_pose(env, obs, info):
    return env.state


SPECS = {
    "obs indices": {"source": "obs", "indices": [2, 0]},
    "obs slice": {"source": "obs", "slice": "1:3"},
    "obs contiguous": {"source": "obs", "indices": [0, 1]},
    "obs key": {"source": "obs", "key": "observation", "indices": [0, 1]},
    "info": {"source": "info", "key": "state"},
    "attr": {"source": "attr", "path": "state"},
    "attr method": {"source": "attr", "path": "pose"},
    "callable": {"source": "callable", "fn": f"{__name__}:robot_pose"},
    "expression": {"source": "expression", "components": ["obs[0] + 1", "info['state'][1]"]},
}


@pytest.mark.parametrize("name", SPECS)
def test_reader_equals_the_general_path_and_returns_a_fresh_float64_copy(name):
    """reader() gives the general extractor's state as a new C-contiguous float64 array sharing no buffer."""
    robot = Robot()
    obs = np.array([0.1, 0.2, 0.3], dtype=np.float32)
    if name == "obs key":
        obs = {"observation": obs.astype(np.float64)}
    info = {"state": robot.state}
    extractor = StateExtractor(StateSpec(**SPECS[name]), 2)
    read = extractor.reader()
    expected = extractor(robot, obs, info)
    state = read(robot, obs, info)
    np.testing.assert_array_equal(state, expected)
    assert state.dtype == np.float64 and state.flags.c_contiguous and state.shape == (2,)
    for buffer in (robot.state, obs["observation"] if name == "obs key" else obs):
        assert not np.shares_memory(state, buffer)
    before = state.copy()
    robot.state += 1.0  # the env changes its buffers in place: the state read earlier must not change
    np.testing.assert_array_equal(state, before)


@pytest.mark.parametrize("name", ["obs slice", "info", "attr", "callable"])
def test_reader_of_a_wrong_shape_raises_the_clear_error(name):
    """A state of the wrong width raises StateShapeError naming the shape, as the general path does."""
    robot = Robot()
    robot.state = np.zeros(3)
    obs = np.zeros(2, dtype=np.float32)  # slice 1:3 of it has one component
    read = StateExtractor(StateSpec(**SPECS[name]), 2).reader()
    with pytest.raises(StateShapeError, match=r"shape \((1|3),\)"):
        read(robot, obs, {"state": robot.state})


def test_reader_of_a_missing_info_key_names_the_keys():
    """A state key missing from info raises StateShapeError listing info's keys."""
    read = StateExtractor(StateSpec(source="info", key="state"), 2).reader()
    with pytest.raises(StateShapeError, match="'pos'"):
        read(None, None, {"pos": [0.0, 0.0]})


PERIODIC = Grid((-1.0, -1.0, -np.pi), (1.0, 1.0, np.pi), (11, 11, 16), periodic=(2,))
FLAT = Grid((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0), (11, 11, 11))


@pytest.mark.parametrize("grid", [PERIODIC, FLAT], ids=["periodic", "flat"])
@pytest.mark.parametrize("region", [Box(lower=(0.0, -0.5, 2.5), upper=(0.5, 0.5, 3.5)),
                                    Ball(center=(0.0, 0.0, 3.0), radius=0.6)], ids=["box", "ball"])
def test_region_detector_equals_the_batched_detector(grid, region):
    """single() of a ttr_goal detector equals the batched membership of the wrapped states, periodic or not."""
    states = np.random.default_rng(0).uniform(-1.0, 1.0, size=(400, 3)) * [1.2, 1.2, 12.0]
    edges = [-np.pi, np.pi, 3 * np.pi, -3 * np.pi, 0.0, -0.0, 2.5, 3.5, 2.5 - 2 * np.pi, 3.5 + 4 * np.pi]
    states = np.vstack([states, [[0.0, 0.0, a] for a in edges], [[0.25, 0.5, a] for a in edges]])
    detector = EventDetector(EventSpec(source="ttr_goal"), region, grid)
    flag = detector.single()
    expected = detector(None, None, {}, states, np.zeros(len(states), bool))
    got = np.array([flag(None, None, {}, s, False) for s in states])
    np.testing.assert_array_equal(got, expected)
    assert 0 < got.sum() < len(got)


def robot_collided(env, obs, info):
    return info["hits"] > 0


@pytest.mark.parametrize(("spec", "info", "terminated", "expected"), [
    ({"source": "info", "key": "is_success"}, {"is_success": np.True_}, False, True),
    ({"source": "info", "key": "is_success"}, {}, True, False),
    ({"source": "terminated"}, {}, np.True_, True),
    ({"source": "terminated"}, {}, False, False),
    ({"source": "none"}, {"is_success": True}, True, False),
    ({"source": "callable", "fn": f"{__name__}:robot_collided"}, {"hits": 2}, False, True),
    ({"source": "callable", "fn": f"{__name__}:robot_collided"}, {"hits": 0}, False, False),
])
def test_event_detector_single_equals_one(spec, info, terminated, expected):
    """single() gives one()'s flag, a Python bool, for every non-set source."""
    detector = EventDetector(EventSpec(**spec))
    flag = detector.single()(None, None, info, np.zeros(2), terminated)
    assert flag is expected
    assert detector.one(None, None, info, np.zeros(2), terminated) == expected


def test_info_detector_still_reports_a_key_that_never_appeared():
    """The single-env info detector watches its key: a misspelt key warns at the first episode's end."""
    detector = EventDetector(EventSpec(source="info", key="is_sucess"))
    flag = detector.single()
    flag(None, None, {"is_success": True}, np.zeros(2), False)
    with pytest.warns(UserWarning, match="is_sucess.*is_success"):
        detector.episode_ended()


def _ttr(outside="clamp"):
    grid = Grid((-1.0, -1.0, -np.pi), (1.0, 1.0, np.pi), (9, 9, 8), periodic=(2,))
    values = np.random.default_rng(3).random(grid.shape)
    return TTRFunction(values, grid, outside=outside)


@pytest.mark.parametrize("policy", ["clamp", "cap", "nan"])
def test_one_state_function_equals_evaluate_one_for_each_outside_policy(policy):
    """one_state_function() gives evaluate_one's (phi, outside), inside and outside the grid."""
    ttr = _ttr(policy)
    phi = ttr.one_state_function()
    states = np.random.default_rng(4).uniform(-1.5, 1.5, size=(300, 3)) * [1, 1, 5]
    states[:3] = [[np.nan, 0, 0], [np.inf, 0, 0], [0, 0, -np.inf]]
    for state in states:
        got, expected = phi(state), ttr.evaluate_one(state)
        np.testing.assert_array_equal(np.array(got, dtype=float), np.array(expected, dtype=float))
        assert type(got[1]) is type(expected[1])


def test_one_state_function_of_a_copy_follows_the_copy_policy():
    """with_policy() gives a copy whose one-state function applies the copy's policy, not the original's."""
    ttr = _ttr("clamp")
    outside = np.array([5.0, 0.0, 0.0])
    capped = ttr.with_policy("cap", unreachable_value=77.0)
    raising = ttr.with_policy("raise")
    assert ttr.one_state_function()(outside)[0] != 77.0
    assert capped.one_state_function()(outside) == (77.0, True)
    with pytest.raises(StateShapeError, match="outside the TTR grid"):
        raising.one_state_function()(outside)


def test_ttr_and_wrapped_env_survive_pickling():
    """A pickled TTRFunction and a pickled wrapped env give the same values and rewards as the originals."""
    ttr = _ttr("cap")
    clone = pickle.loads(pickle.dumps(ttr))
    state = np.array([0.3, -0.2, 1.0])
    assert clone.one_state_function()(state) == ttr.evaluate_one(state)
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), "examples/point_ttr.yaml")
    env.reset(seed=0)
    copy = pickle.loads(pickle.dumps(env))
    action = np.array([0.3, 0.2], dtype=np.float32)
    for _ in range(5):
        a, b = env.step(action), copy.step(action)
        assert a[1] == b[1] and a[4]["ttr"] == b[4]["ttr"]


def test_reader_of_the_whole_observation_skips_the_selection_but_stays_correct():
    """indices covering the whole observation space give the same state, and still the right one if the
    env's observation is wider than its space says."""
    space = gym.spaces.Box(-1.0, 1.0, shape=(2,))
    extractor = StateExtractor(StateSpec(source="obs", indices=[0, 1]), 2)
    read = extractor.reader(space)
    obs = np.array([0.5, -0.25], dtype=np.float32)
    np.testing.assert_array_equal(read(None, obs, {}), [0.5, -0.25])
    assert not np.shares_memory(read(None, obs, {}), obs)
    np.testing.assert_array_equal(read(None, np.array([0.5, -0.25, 9.0]), {}), [0.5, -0.25])
    dict_space = gym.spaces.Dict({"observation": space})
    keyed = StateExtractor(StateSpec(source="obs", key="observation", slice="0:2"), 2).reader(dict_space)
    np.testing.assert_array_equal(keyed(None, {"observation": obs}, {}), [0.5, -0.25])


def test_expression_reader_reads_info_and_env_when_the_expressions_use_them():
    """An expression state that uses info or env gets them in its scope; one that uses only obs still works."""
    robot = Robot()
    both = StateExtractor(StateSpec(source="expression", components=["env.state[0]", "info['speed'] * obs[1]"]), 2)
    np.testing.assert_array_equal(both.reader()(robot, np.array([1.0, 2.0]), {"speed": 3.0}), [0.25, 6.0])
    only_obs = StateExtractor(StateSpec(source="expression", define={"k": "obs[0] * 2"}, components=["k", "obs[1]"]), 2)
    np.testing.assert_array_equal(only_obs.reader()(None, np.array([1.0, 2.0], np.float32), {}), [2.0, 2.0])


@pytest.mark.parametrize("components", [["obs[2]", "obs[0]"], ["obs[-1]", "obs[1]"], ["obs[1]", "obs[1]"]])
def test_expression_of_plain_obs_elements_reads_like_indices(components):
    """Components that are all obs[i] give the expression's state, as a fresh float64 array."""
    obs = np.array([0.1, 0.2, 0.3], dtype=np.float32)
    extractor = StateExtractor(StateSpec(source="expression", components=components), 2)
    state = extractor.reader(gym.spaces.Box(-1.0, 1.0, shape=(3,)))(None, obs, {})
    np.testing.assert_array_equal(state, extractor(None, obs, {}))
    np.testing.assert_array_equal(state, [float(obs[int(c[4:-1])]) for c in components])
    assert state.dtype == np.float64 and not np.shares_memory(state, obs)


def test_expression_beyond_the_observation_is_a_config_error_at_wrap_time():
    """obs[5] of a 2-element observation is refused when the env is wrapped, naming the field and the width."""
    from ttr_core.errors import ConfigError

    cfg = {"state": {"source": "expression", "components": ["obs[0]", "2 * obs[5]"]},
           "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
           "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [11, 11]},
           "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15}}
    with pytest.raises(ConfigError, match=r"state.components\[1\]: obs\[5\] .* has 2 elements"):
        TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), cfg)
    cfg["state"] = {"source": "expression", "define": {"k": "obs[-3]"}, "components": ["k", "obs[1]"]}
    with pytest.raises(ConfigError, match=r"state.define.k: obs\[-3\]"):
        TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), cfg)


def test_setting_the_outside_policy_re_picks_the_one_state_function():
    """Assigning ttr.outside changes what one_state_function() gives outside the grid; a bad policy is refused."""
    from ttr_core.errors import ConfigError

    ttr = _ttr("clamp")
    outside, inside = np.array([5.0, 0.0, 0.0]), np.array([0.2, 0.1, 0.5])
    clamped = ttr.one_state_function()(outside)
    assert clamped[1] is True and np.isfinite(clamped[0])
    ttr.outside = "nan"
    value, flag = ttr.one_state_function()(outside)
    assert np.isnan(value) and flag is True
    assert ttr.one_state_function()(inside) == ttr.evaluate_one(inside)
    with pytest.raises(ConfigError, match="outside policy"):
        ttr.outside = "wrap"
    assert ttr.outside == "nan"


def test_episode_recorder_gives_the_same_totals_as_add():
    """EpisodeSums.recorder() records steps as add() does, over several episodes and a reset."""
    from ttr_adapters.episodes import EpisodeSums

    by_add, by_record = EpisodeSums(), EpisodeSums()
    record = by_record.recorder()
    rng = np.random.default_rng(0)
    for episode in range(3):
        for _ in range(5 + episode):
            step = (float(rng.normal()), float(rng.normal()), {"ttr": float(rng.random()), "reward_original": 1.0})
            by_add.add(*step)
            record(step)
        assert by_record.pop() == by_add.pop()
        if episode == 1:
            by_add.reset(), by_record.reset()
    record((1.0, 2.0, {}))
    assert by_record.pop() == {"shaped": 1.0, "original": 2.0}
