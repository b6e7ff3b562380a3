"""Goal-conditioned envs: one TTR in the goal's frame, or one TTR per goal, both exact where a closed form exists."""

import math

import gymnasium as gym
import numpy as np
import pytest

from tests.adapters.goal_envs import GoalPoint
from tests.references import dubins_disk_ttr, isotropic_ttr
from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.config import GoalConditionSpec, load_env_config
from ttr_adapters.extract import StateExtractor
from ttr_adapters.goals import to_goal_frame
from ttr_adapters.gymnasium import TTRReward, TTRRewardVector
from ttr_core.errors import ConfigError
from ttr_core.pipeline import TTRProblem

POINT = {
    "state": {"source": "obs", "key": "observation"},
    "goal_conditioned": {"goal": ["desired_goal[0]", "desired_goal[1]"]},
    "goal_detection": {"source": "ttr_goal"},
    "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
    "grid": {"lower": [-2, -2], "upper": [2, 2], "shape": [81, 81]},
    "goal": {"type": "ball", "center": [0, 0], "radius": 0.2},
}
WALL = {"type": "box", "lower": [-0.1, -1.0], "upper": [0.1, 0.6]}


def test_goal_frame_gives_the_time_to_each_goal():
    """goal_frame: phi at reset is |s - g| - r for every drawn goal, from one TTR solved at the origin."""
    env = TTRReward(GoalPoint(), POINT)
    for seed in range(8):
        obs, info = env.reset(seed=seed)
        expected = isotropic_ttr(obs["observation"][None], obs["desired_goal"], 0.2)[0]
        assert info["ttr"] == pytest.approx(expected, abs=0.03)


def test_the_goal_frame_rotates_the_pose_about_the_goal():
    """to_goal_frame: the goal itself maps to 0, a point ahead of the goal to +x, one on its left to +y."""
    spec = GoalConditionSpec(goal=["0", "0", "0"], rotation=[0, 1, 2])
    goal = np.array([1.0, 2.0, math.pi / 2])
    ahead, left = goal + [0.0, 0.5, 0.1], goal + [-0.5, 0.0, 0.0]
    rel = to_goal_frame(np.stack([goal, ahead, left]), np.stack([goal] * 3), spec)
    assert rel == pytest.approx(np.array([[0, 0, 0], [0.5, 0, 0.1], [0, 0.5, 0]]), abs=1e-12)


def test_rotated_dubins_ttr_is_the_exact_cs_path_time():
    """A Dubins car in the frame of goals anywhere, at any heading, gets the CS-path time to the goal disk."""
    config = {
        "state": {"source": "expression", "components": ["observation[0]", "observation[1]", "observation[2]"]},
        "goal_conditioned": {"goal": ["desired_goal[0]", "desired_goal[1]", "desired_goal[2]"],
                             "rotation": [0, 1, 2]},
        "model": {"name": "dubins", "params": {"speed": 1.0, "max_turn_rate": 1.0}},
        "grid": {"lower": [-5, -5, -math.pi], "upper": [5, 5, math.pi], "shape": [41, 41, 24], "periodic": [2]},
        "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
        "solver": {"name": "semi_lagrangian", "settings": {"tol": 1e-4}},
    }  # fmt: skip
    fn = TTRRewardFunction(config)
    cfg = fn.config
    rng = np.random.default_rng(0)
    goals = np.column_stack([rng.uniform(-3, 3, (400, 2)), rng.uniform(-math.pi, math.pi, 400)])
    offsets = np.column_stack([rng.uniform(-3.5, 3.5, (400, 2)), rng.uniform(-math.pi, math.pi, 400)])
    states = goals + offsets
    extract = StateExtractor(cfg.state, 3, cfg.goal_conditioned)
    relative = extract(None, {"observation": states, "desired_goal": goals}, {}, batched=True)
    c, s = np.cos(goals[:, 2]), np.sin(goals[:, 2])  # R(-g_heading) (s - g), written out
    by_hand = np.column_stack([c * offsets[:, 0] + s * offsets[:, 1], -s * offsets[:, 0] + c * offsets[:, 1],
                               offsets[:, 2]])
    assert relative == pytest.approx(by_hand, abs=1e-12)
    far = np.hypot(by_hand[:, 0], by_hand[:, 1]) > 2.5
    far &= (np.abs(by_hand[:, 0]) < 3.5) & (np.abs(by_hand[:, 1]) < 3.5)
    phi, _ = fn.ttr.evaluate(relative[far])
    exact = dubins_disk_ttr(by_hand[far], 0.5)
    assert far.sum() > 50
    assert np.mean(np.abs(phi - exact) / exact) < 0.08


@pytest.mark.parametrize("change, field, words", [
    ({"obstacles": [WALL]}, "goal_conditioned.mode", "obstacles"),
    ({"model": {"name": "casadi", "params": {"states": ["x", "y"], "controls": ["u"], "f": ["u - 0.1*x", "0"],
                                             "control_lower": [-1], "control_upper": [1]}}},
     "goal_conditioned.mode", "state axis 0"),
])  # fmt: skip
def test_goal_frame_refuses_what_would_make_it_wrong(change, field, words):
    """goal_frame refuses world-fixed obstacles and dynamics that change with position, pointing to per_goal."""
    with pytest.raises(ConfigError, match=f"{words}.*per_goal") as info:
        TTRRewardFunction({**POINT, **change})
    assert info.value.field == field


def test_goal_frame_refuses_a_rotation_the_dynamics_do_not_share():
    """A rotation is refused when f does not turn with the pose (x' = speed whatever the heading)."""
    config = {
        **POINT,
        "goal_conditioned": {"goal": ["0", "0", "0"], "rotation": [0, 1, 2]},
        "model": {"name": "casadi", "params": {"states": ["x", "y", "h"], "controls": ["w"], "f": ["1", "0", "w"],
                                               "control_lower": [-1], "control_upper": [1]}},
        "grid": {"lower": [-2, -2, -math.pi], "upper": [2, 2, math.pi], "shape": [11, 11, 8], "periodic": [2]},
        "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
    }  # fmt: skip
    with pytest.raises(ConfigError, match="rotated") as info:
        TTRRewardFunction(config)
    assert info.value.field == "goal_conditioned.rotation"


def per_goal_config(resolution: float = 0.5) -> dict:
    return {**POINT, "obstacles": [WALL],
            "goal_conditioned": {**POINT["goal_conditioned"], "mode": "per_goal", "resolution": resolution}}


def test_per_goal_solves_each_goal_once_and_matches_a_solve_for_that_goal():
    """per_goal: each rounded goal is solved once, and phi equals the TTR of the config with the goal moved there."""
    goals = [[-1.0, 0.0], [1.0, 0.0]]
    env = TTRReward(GoalPoint(goals=goals, noise=0.2), per_goal_config(resolution=1.0))
    for seed in range(10):
        obs, info = env.reset(seed=seed)
        goal = np.round(obs["desired_goal"])
        moved = load_env_config({**per_goal_config(), "goal": {**POINT["goal"], "center": list(goal)}})
        direct = TTRProblem.from_config(moved).solve_cached()[0]
        assert info["ttr"] == pytest.approx(direct(obs["observation"]), abs=1e-12)
    keys = [key for key, _ in env.get_wrapper_attr("ttr").solves]
    assert sorted(keys) == [(-1.0, 0.0), (1.0, 0.0)]  # ten episodes, two solves


def test_per_goal_detects_the_goal_of_each_episode():
    """ttr_goal detection under per_goal fires in the moved goal set, and the wall cost the detour."""
    env = TTRReward(GoalPoint(goals=[[1.0, 0.0]], step_size=0.0), per_goal_config(resolution=0.0))
    obs, info = env.reset(seed=0)
    fn = env.get_wrapper_attr("reward_fn")
    goal = obs["desired_goal"]
    assert fn.goal_set.contains(np.array([[*goal, *goal], [*(goal + 0.3), *goal]])).tolist() == [True, False]
    behind = np.array([-1.0, 0.0, *goal])  # the wall at x = 0 stands between: longer than the straight line
    assert fn.ttr.evaluate_one(behind)[0] > isotropic_ttr(behind[None, :2], goal, 0.2)[0] + 0.1


@pytest.mark.parametrize("mode", ["goal_frame", "per_goal"])
def test_vector_and_single_wrappers_agree(mode):
    """Under both modes the vector wrapper's rewards and phi equal the single-env wrapper's, env by env."""
    config = per_goal_config() if mode == "per_goal" else {**POINT, "transform": {"name": "potential"}}
    singles = [TTRReward(GoalPoint(goals=[[-1, 0.5], [1, 0.5]], noise=0.3), config) for _ in range(3)]
    vector = TTRRewardVector(gym.vector.SyncVectorEnv([lambda: GoalPoint(goals=[[-1, 0.5], [1, 0.5]], noise=0.3)] * 3),
                             config)
    vector.reset(seed=[0, 1, 2])
    for i, env in enumerate(singles):
        env.reset(seed=i)
    rng = np.random.default_rng(0)
    for _ in range(5):
        actions = rng.uniform(-1, 1, (3, 2))
        _, rewards, _, _, infos = vector.step(actions)
        for i, env in enumerate(singles):
            _, reward, _, _, info = env.step(actions[i])
            assert rewards[i] == pytest.approx(reward, abs=1e-12) and infos["ttr"][i] == pytest.approx(info["ttr"])


def test_a_pinned_ttr_cannot_serve_every_goal():
    """ttr= with per_goal is one clear error: a pinned TTR was solved for one goal."""
    with pytest.raises(ConfigError, match="per_goal") as info:
        TTRRewardFunction(per_goal_config(), ttr="missing.npz")
    assert info.value.field == "ttr"


def test_goal_conditioning_config_errors_name_their_field():
    """Axes that do not match the goal, or a rotation under per_goal, fail validation naming the field."""
    with pytest.raises(ConfigError, match="goal_conditioned.axes"):
        load_env_config({**POINT, "goal_conditioned": {"goal": ["1", "2"], "axes": [0]}})
    with pytest.raises(ConfigError, match="rotation is for mode: goal_frame"):
        load_env_config({**POINT, "goal_conditioned": {"goal": ["1", "2", "3"], "mode": "per_goal", "rotation": [0, 1, 2]}})
