"""An episode that starts where the TTR is unreachable gets one UnreachableStartWarning per wrapper, with the count."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
import yaml

import ttr_tasks  # noqa: F401 (registers TTRPoint-v0)
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector
from ttr_adapters.start_watch import StartWatch, UnreachableStartWarning

POINT = "examples/point_ttr.yaml"


def walled_config():
    """The point env's config with walls that close off its start box ([-0.9, -0.5]^2) against the grid's corner:
    every start is unreachable."""
    config = yaml.safe_load(open(POINT))
    config["solver"] = {"name": "semi_lagrangian"}
    config["obstacles"] = [{"type": "box", "lower": [-1.0, -0.4], "upper": [-0.3, -0.3]},
                           {"type": "box", "lower": [-0.4, -1.0], "upper": [-0.3, -0.3]}]
    return config


def test_the_watch_warns_once_with_the_count_and_the_first_state():
    watch = StartWatch(cap=17.4, names=("x", "y", "theta"))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnreachableStartWarning)
        watch.check(np.array([[0.0, -3.5, 1.6]]), np.array([9.1]))  # below the cap: nothing
    with pytest.warns(UnreachableStartWarning, match=r"2 of 3 episode start\(s\) .*\(x=0.5, y=-3.5, theta=0.2\).*"
                                                     r"reads the cap, 17.4"):
        watch.check(np.array([[0.0, -3.5, 1.6], [0.5, -3.5, 0.2], [0.1, -3.2, 3.0]]), np.array([9.1, 17.4, 17.4]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnreachableStartWarning)
        watch.check(np.array([[0.5, -3.5, 0.2]]), np.array([17.4]))  # once per wrapper
    silent = StartWatch(cap=None, names=("x",))
    silent.check(np.array([[0.0]]), np.array([np.inf]))  # no cap to read: nothing to watch
    assert silent.warned and not StartWatch(cap=1.0, names=("x",)).warned


def test_a_ttr_with_no_unreachable_cell_is_not_watched():
    """The open point layout: every cell reaches the goal, so its farthest start, which may read the cap (the
    largest finite value), is not an unreachable one."""
    from ttr_adapters.batch import TTRRewardFunction

    function = TTRRewardFunction(POINT)
    assert np.isfinite(function.ttr.values).all() and function.start_watch.cap is None


def test_the_single_env_wrapper_warns_at_the_first_reset_in_a_walled_start():
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), walled_config())
    with pytest.warns(UnreachableStartWarning, match=r"1 of 1 episode start\(s\) lie where the TTR is unreachable"):
        _, info = env.reset(seed=0)
    assert info["ttr"] == pytest.approx(env.ttr.cap)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnreachableStartWarning)
        env.reset(seed=1)


def test_the_open_layout_resets_without_a_warning():
    env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), POINT)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnreachableStartWarning)
        for seed in range(5):
            env.reset(seed=seed)


def test_the_vector_and_sb3_wrappers_count_every_start():
    from stable_baselines3.common.vec_env import DummyVecEnv

    from ttr_adapters.sb3 import VecTTRReward

    vector = TTRRewardVector(gym.vector.SyncVectorEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")] * 3), walled_config())
    with pytest.warns(UnreachableStartWarning, match=r"3 of 3 episode start\(s\)"):
        vector.reset(seed=0)
    sb3 = VecTTRReward(DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")] * 2), walled_config())
    with pytest.warns(UnreachableStartWarning, match=r"2 of 2 episode start\(s\)"):
        sb3.reset()


def test_rsl_rl_warns_at_its_first_states():
    """rsl-rl reads its first states when it is built (its VecEnv API has no reset)."""
    pytest.importorskip("rsl_rl")
    from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
    from ttr_tasks.batched_car import BatchedCarEnv

    config = yaml.safe_load(open("examples/car_rsl_rl.yaml"))
    config["grid"]["shape"] = [41, 41, 16]
    config["obstacles"] = [{"type": "box", "lower": lower, "upper": upper, "dims": [0, 1]} for lower, upper in
                           (([-1.8, -4.8], [1.8, -4.4]), ([-1.8, -2.6], [1.8, -2.2]),
                            ([-1.8, -4.8], [-1.4, -2.2]), ([1.4, -4.8], [1.8, -2.2]))]  # a ring round the start area
    with pytest.warns(UnreachableStartWarning, match=r"4 of 4 episode start\(s\)") as caught:
        RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=4, dtype="float64"), seed=0), config)
    # docs/reliability.md shows this message, wrapped at 100 columns
    page = open("docs/reliability.md").read()
    shown = page.split("```text\nUnreachableStartWarning: ", 1)[1].split("```", 1)[0]
    message = next(str(w.message) for w in caught if w.category is UnreachableStartWarning)
    assert " ".join(shown.split()) == message


def test_pettingzoo_warns_at_the_agents_first_states():
    """Two cars, one shared section whose goal sits in a walled corner: every agent's start is unreachable."""
    pytest.importorskip("pettingzoo")
    from ttr_adapters.pettingzoo import TTRRewardParallel
    from ttr_tasks.multi_car import MultiCarEnv

    config = yaml.safe_load(open("examples/multi_car_ttr.yaml"))
    shared = {**config["common"], "goal": config["agents"]["car_0"]["goal"]}
    shared["grid"]["shape"] = [41, 41, 16]
    shared["obstacles"] += [{"type": "box", "lower": [2.8, 2.8], "upper": [4.78, 3.1], "dims": [0, 1]},
                            {"type": "box", "lower": [2.8, 2.8], "upper": [3.1, 4.78], "dims": [0, 1]}]
    env = TTRRewardParallel(MultiCarEnv(num_cars=2), shared)
    with pytest.warns(UnreachableStartWarning, match=r"1 of 1 episode start\(s\)") as caught:
        env.reset(seed=0)
    assert sum(w.category is UnreachableStartWarning for w in caught) == 1  # one function shared by both agents
