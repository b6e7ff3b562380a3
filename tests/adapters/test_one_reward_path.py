"""One reward path: the single-env and vector wrappers give bit-identical rewards and the same info keys,
for every transform, state source and event source, under both autoreset modes."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from ttr_adapters.gymnasium import TTRReward, TTRRewardVector
from ttr_core.errors import ConfigError
from ttr_core.plugins.registry import get_registry
from ttr_tasks.point import PointGoalEnv

N_ENVS, STEPS, LIMIT = 3, 90, 25


class InfoPoint(PointGoalEnv):
    """TTRPoint with its state in info["state"] too."""

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        info["state"] = self.state.copy()
        return obs, reward, terminated, truncated, info

    def reset(self, *, seed=None, options=None):
        obs, info = super().reset(seed=seed, options=options)
        info["state"] = self.state.copy()
        return obs, info


def point_state(env, obs, info):
    """The callable state source: the robot's state, of one env or of every sub-env."""
    if hasattr(env, "get_attr"):
        return np.stack(env.get_attr("state"))
    return env.unwrapped.state


STATES = {
    "obs": {"source": "obs", "indices": [0, 1]},
    "info": {"source": "info", "key": "state"},
    "attr": {"source": "attr", "path": "state"},
    "callable": {"source": "callable", "fn": f"{__name__}:point_state"},
    "expression": {"source": "expression", "components": ["obs[0]", "2 * obs[1] / 2"]},
}
EVENTS = {
    "info": ({"source": "info", "key": "is_success"}, {"source": "info", "key": "collision"}),
    "ttr_goal": ({"source": "ttr_goal"}, {"source": "terminated"}),
    "none": ({"source": "none"}, {"source": "none"}),
}
PARAMS = {"distance": {"target": [0.6, 0.6]}, "distance_progress": {"target": [0.6, 0.6]},
          "distance_potential": {"target": [0.6, 0.6]}}


def config(state, events, transform):
    return {
        "state": STATES[state], "goal_detection": EVENTS[events][0], "collision_detection": EVENTS[events][1],
        "transform": {"name": transform, "params": PARAMS.get(transform, {})}, "gamma": 0.9,
        "model": {"name": "isotropic", "params": {"dim": 2, "max_speed": 1.0}},
        "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [21, 21]},
        "goal": {"type": "ball", "center": [0.6, 0.6], "radius": 0.15},
    }


def make_env():
    return gym.wrappers.TimeLimit(InfoPoint(start_low=(0.2, 0.2), start_high=(0.5, 0.5)), LIMIT)


def ttr_keys(info, j=None):
    """The wrapper's keys of one env's info (env j of a vector info)."""
    keys = {k: v for k, v in info.items() if k in ("reward_original", "reward_shaped") or k.startswith("ttr")}
    keys.pop("_ttr_episode", None)
    if j is None:
        return keys
    out = {}
    for k, v in keys.items():
        if k == "ttr_episode":
            if info["_ttr_episode"][j]:
                out[k] = {name: total[j] for name, total in v.items()}
        else:
            out[k] = v[j]
    return out


def plain(value):
    """numpy scalars as Python floats, recursively, so == compares values bit for bit."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    return float(value)


def run_vector(cfg, mode):
    """Per env: the actions of its real steps, and their rewards and wrapper info."""
    envs = TTRRewardVector(SyncVectorEnv([make_env] * N_ENVS, autoreset_mode=mode), cfg)
    envs.reset(seed=7)
    rng = np.random.default_rng(3)
    steps = [[] for _ in range(N_ENVS)]
    resetting = np.zeros(N_ENVS, dtype=bool)
    for _ in range(STEPS):
        actions = rng.uniform(-1, 1, size=(N_ENVS, 2)).astype(np.float32)
        _, rewards, terminated, truncated, info = envs.step(actions)
        for j in range(N_ENVS):
            if not resetting[j]:  # NEXT_STEP: the step after an episode's end only resets
                steps[j].append((actions[j], rewards[j], ttr_keys(info, j), terminated[j] or truncated[j]))
        resetting = (terminated | truncated) if mode == AutoresetMode.NEXT_STEP else resetting
    return steps


def compare_single(cfg, steps):
    """Replay each env's actions through the single-env wrapper and compare rewards and keys exactly."""
    for j, trace in enumerate(steps):
        env = TTRReward(make_env(), cfg)
        env.reset(seed=7 + j)
        for actions, reward, keys, done in trace:
            _, single_reward, terminated, truncated, info = env.step(actions)
            assert single_reward == reward
            assert plain(ttr_keys(info)) == plain(keys)  # the same keys, bit-identical values
            assert (terminated or truncated) == done
            if done:
                env.reset()


CASES = [(s, e, "potential") for s in STATES for e in EVENTS]
CASES += [("obs", "info", t) for t in sorted(get_registry().entries["transform"]) if t != "potential"]


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP], ids=["next_step", "same_step"])
@pytest.mark.parametrize(("state", "events", "transform"), CASES)
def test_single_and_vector_wrappers_agree_bit_for_bit(state, events, transform, mode):
    """Every step's reward, phi, parts and episode totals are equal in TTRReward and TTRRewardVector."""
    cfg = config(state, events, transform)
    if mode == AutoresetMode.SAME_STEP and state in ("attr", "callable"):
        with pytest.raises(ConfigError, match="SAME_STEP"):
            TTRRewardVector(SyncVectorEnv([make_env] * N_ENVS, autoreset_mode=mode), cfg)
        return
    steps = run_vector(cfg, mode)
    assert sum(done for trace in steps for *_, done in trace) >= 3  # episode ends are covered
    compare_single(cfg, steps)


def test_episode_totals_are_the_sums_of_the_steps():
    """At an episode's end info["ttr_episode"] holds the sums of the shaped and original rewards and of every part."""
    env = TTRReward(make_env(), config("obs", "info", "progress"))
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    shaped = original = progress = 0.0
    while True:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        shaped, original, progress = shaped + reward, original + info["reward_original"], progress + info["ttr/progress"]
        if terminated or truncated:
            break
    totals = info["ttr_episode"]
    assert totals["shaped"] == pytest.approx(shaped) and totals["original"] == pytest.approx(original)
    assert totals["progress"] == pytest.approx(progress)


def test_same_step_events_read_the_final_info():
    """Under SAME_STEP the goal of the step that ended an episode is read from final_info, not the reset info."""
    cfg = config("obs", "info", "sparse")
    envs = TTRRewardVector(SyncVectorEnv([make_env], autoreset_mode=AutoresetMode.SAME_STEP), cfg)
    envs.reset(seed=0)
    rewards = []
    for _ in range(40):
        _, r, *_ = envs.step(np.array([[1.0, 1.0]], dtype=np.float32))
        rewards.append(r[0])
    assert 1000.0 in rewards  # driving at the goal from (0.2-0.5, 0.2-0.5) reaches it
