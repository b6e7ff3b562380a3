"""The env stack of one run: task env -> actions in [-1, 1] -> TTR reward -> VecNormalize.

``VecNormalize`` sits outside the reward, so the reward reads raw observations (as
:class:`~ttr_adapters.sb3.VecTTRReward` requires) and the learner sees normalized ones.
"""

from __future__ import annotations

import copy
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecEnvWrapper, VecMonitor

from ttr_adapters.sb3 import VectorEnvToSB3, VecTTRReward
from ttr_experiments.config import RewardSpec, TaskSpec
from ttr_tasks import find_task, make_batched, register_tasks


class VecRescaleAction(VecEnvWrapper):
    """Actions in ``[-1, 1]`` mapped affinely onto the wrapped VecEnv's Box action space,
    so Gaussian policies start at the middle of the range instead of at 0 (zero thrust,
    zero speed)."""

    def __init__(self, venv: VecEnv) -> None:
        box = venv.action_space
        self._low, self._high = box.low.astype(np.float64), box.high.astype(np.float64)
        unit = spaces.Box(-1.0, 1.0, shape=box.shape, dtype=np.float32)
        super().__init__(venv, action_space=unit)

    def step_async(self, actions: np.ndarray) -> None:
        unit = np.clip(np.asarray(actions, dtype=np.float64), -1.0, 1.0)
        self.venv.step_async((self._low + (unit + 1.0) * 0.5 * (self._high - self._low)).astype(np.float32))

    def reset(self) -> Any:
        return self.venv.reset()

    def step_wait(self) -> Any:
        return self.venv.step_wait()


def _batched(task: TaskSpec) -> bool:
    """Whether the task's env is a registered batched task (``num_envs`` copies in one object)."""
    found = find_task(task.env)
    return found is not None and found.batched


def _one_env(task: TaskSpec) -> Any:
    """One unwrapped instance of the task's env, to ask it about itself."""
    if _batched(task):
        return make_batched(task.env, 1, **task.kwargs)
    register_tasks()
    return gym.make(task.env, **task.kwargs).unwrapped


def task_attribute(task: TaskSpec, name: str, default: Any = None) -> Any:
    """The attribute ``name`` of one unwrapped instance of the task's env (``stratum``,
    ``start_area``), else ``default``: the env says what it is, no one guesses from its name."""
    env = _one_env(task)
    try:
        return getattr(env, name, default)
    finally:
        env.close()


def task_stratum(task: TaskSpec) -> str:
    """The task's stratum: its ``stratum`` field, else the env's ``stratum`` attribute, else ``""``."""
    if task.stratum is not None:
        return task.stratum
    return str(task_attribute(task, "stratum", ""))


def base_vec_env(task: TaskSpec, n_envs: int) -> VecEnv:
    """The task's envs as one SB3 VecEnv (no reward wrapper, no normalization)."""
    if _batched(task):
        venv: VecEnv = VectorEnvToSB3(make_batched(task.env, n_envs, **task.kwargs))
    else:
        register_tasks()
        venv = DummyVecEnv([lambda: gym.make(task.env, **task.kwargs)] * n_envs)
    venv = VecMonitor(venv)
    return VecRescaleAction(venv) if task.rescale_actions else venv


def reward_config(task: TaskSpec, reward: RewardSpec, gamma: float, scale: float | None = None) -> dict:
    """The task's TTR config with the run's transform, model and discount in place."""
    config = task_ttr_config(task)
    if reward.model is not None:
        config["model"] = dict(reward.model)
    if reward.goal_inset is not None:
        config["goal"] = inset_goal(config.get("goal"), reward.goal_inset)
    params = dict(reward.params)
    if scale is not None:
        params["scale"] = scale
    config["transform"] = {"name": reward.transform, "params": params}
    config["gamma"] = gamma
    return config


def inset_goal(goal: Any, inset: list[float]) -> dict:
    """The goal box ``goal`` (a config dict) shrunk by ``inset[k]`` on each side of its ``k``-th axis.

    Raises:
        ConfigError: the goal is not a box, ``inset`` has not one entry per axis of the box, or
            the box would vanish (naming ``goal_inset``, its value and the box).
    """
    from ttr_core.config.numbers import parse_number
    from ttr_core.errors import ConfigError

    if not isinstance(goal, dict) or goal.get("type") != "box":
        raise ConfigError(f"goal_inset={inset}: the task's TTR goal is not a box ({goal!r}); drop goal_inset "
                          "or give the task a box goal", field="goal_inset", value=inset)
    lower, upper = ([float(parse_number(v)) for v in goal[side]] for side in ("lower", "upper"))  # "pi/4" too
    if len(inset) != len(lower):
        raise ConfigError(f"goal_inset={inset}: one inset per axis of the goal box, {len(lower)} "
                          f"(lower {lower}, upper {upper})", field="goal_inset", value=inset)
    shrunk_lower = [lo + d for lo, d in zip(lower, inset, strict=True)]
    shrunk_upper = [hi - d for hi, d in zip(upper, inset, strict=True)]
    if any(lo >= hi for lo, hi in zip(shrunk_lower, shrunk_upper, strict=True)):
        raise ConfigError(f"goal_inset={inset} leaves nothing of the goal box (lower {lower}, upper {upper}): "
                          "each inset must be less than half the box's width on its axis", field="goal_inset",
                          value=inset)
    return {**goal, "lower": shrunk_lower, "upper": shrunk_upper}


def task_ttr_config(task: TaskSpec) -> dict:
    """The task's own TTR config: its ``ttr_config`` with, under ``ttr_from_env``, the env's
    obstacles, goal and grid (a generated layout's), and no ``env`` section."""
    if isinstance(task.ttr_config, dict):  # inline (ttr_experiments.portable)
        config = copy.deepcopy(task.ttr_config)
    else:
        with open(task.ttr_config) as handle:
            config = yaml.safe_load(handle)
    config.pop("env", None)
    if task.ttr_from_env is not None:
        env = _one_env(task)
        if not hasattr(env, "ttr_config"):
            from ttr_core.errors import ConfigError

            raise ConfigError(f"ttr_from_env: the env {task.env!r} has no ttr_config() method to take its TTR from; "
                              "drop ttr_from_env and give the whole TTR in ttr_config", field="ttr_from_env",
                              value=task.ttr_from_env)
        config.update(env.ttr_config(**task.ttr_from_env))
        env.close()
    return config


def start_potential(task: TaskSpec, reward: RewardSpec, gamma: float, samples: int = 256, ttr: Any = None) -> float:
    """The mean potential of the reward (phi, or the distance of a distance transform) over
    ``samples`` start states of the task (fixed seeds); ``ttr`` a solved TTR to use."""
    from ttr_adapters.batch import TTRRewardFunction

    function = TTRRewardFunction(reward_config(task, reward, gamma), ttr=ttr)
    states = start_states(task, function, samples)
    transform = function.transform  # as the run builds it (target: goal resolved)
    if hasattr(transform, "distance"):
        return float(np.mean(transform.distance(states)))
    return float(np.mean(function.ttr.evaluate(states)[0]))


def start_states(task: TaskSpec, function: Any, samples: int = 256) -> np.ndarray:
    """``(samples, n)`` start states of the task (fixed seeds), read as ``function`` (a
    :class:`~ttr_adapters.batch.TTRRewardFunction`) reads the env's state."""
    from ttr_adapters.extract import StateExtractor

    extract = StateExtractor(function.config.state, function.problem.model.state_dim)
    n_envs = min(samples, 32)
    venv = base_vec_env(task, n_envs)
    states = []
    for k in range(-(-samples // n_envs)):
        venv.seed(12_345 + k * n_envs)
        states.append(extract(None, venv.reset(), {}, batched=True))
    venv.close()
    return np.concatenate(states)[:samples]


def training_vec_env(task: TaskSpec, reward: RewardSpec, n_envs: int, seed: int, gamma: float,
                     scale: float | None = None, ttr: Any = None) -> VecEnv:
    """Task envs with the run's reward (not yet normalized), seeded; ``ttr`` a solved TTR to use."""
    venv = VecTTRReward(base_vec_env(task, n_envs), reward_config(task, reward, gamma, scale), ttr=ttr)
    venv.seed(seed)
    return venv
