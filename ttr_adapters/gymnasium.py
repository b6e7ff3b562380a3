"""gymnasium wrappers that replace (or shape) the reward with the TTR reward.

* :class:`TTRReward`: one env; it needs s and s', so it is a ``gymnasium.Wrapper``,
  not a ``RewardWrapper``. It keeps the environment's reward in
  ``info["reward_original"]`` and adds ``info["ttr"]``, ``info["reward_shaped"]``,
  ``info["ttr/<part>"]`` for every part of the transform and, at an episode's end,
  ``info["ttr_episode"]`` (:mod:`ttr_adapters.episodes`).
* :class:`~ttr_adapters.gymnasium_vector.TTRRewardVector` (re-exported here): the batched
  version for ``gymnasium.vector`` envs,
  correct under both autoreset modes, with the same keys as arrays. Both wrappers give
  the same rewards (tested bit for bit for every transform, state source and event source).
* :func:`make`, :func:`wrap`, :func:`wrapper_spec`: build from a config.

``gymnasium.make`` has no ``additional_wrappers`` argument in gymnasium 1.4; attach the
wrapper through the spec instead::

    spec = dataclasses.replace(gym.spec("MountainCarContinuous-v0"),
                               additional_wrappers=(wrapper_spec("car.yaml"),))
    env = gym.make(spec)
"""

from __future__ import annotations

import importlib
import os
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium.envs.registration import WrapperSpec
from gymnasium.error import ResetNeeded
from gymnasium.utils import RecordConstructorArgs
from gymnasium.vector import VectorEnv
from pydantic import BaseModel

from ttr_adapters.config import config_source, load_env_config
from ttr_adapters.episodes import EPISODE_KEY, PART_PREFIX, EpisodeSums
from ttr_adapters.gymnasium_vector import TTRRewardVector
from ttr_adapters.relabel import PREV_KEY, GoalRelabeller
from ttr_adapters.wrapper_logic import WrapperLogic
from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import RewardTransform

__all__ = ["TTRReward", "TTRRewardVector", "make", "wrap", "wrapper_spec"]


class TTRReward(gym.Wrapper, RecordConstructorArgs, WrapperLogic):
    """Replace an env's reward with a TTR-based reward (Eq. (approx_r) by default).

    A vector version of the wrapper exists: :class:`TTRRewardVector`.

    Note:
        The constructor's ``config`` is a YAML path or a dict, and ``ttr`` may be a cache
        key or an ``.npz`` path, so the wrapper is recorded in ``env.spec`` and
        ``gym.make(env.spec)`` rebuilds it. ``ttr`` and ``transform`` also accept objects
        for convenience; those are not serialisable.

    Example:
        >>> import gymnasium as gym, ttr_tasks
        >>> env = TTRReward(gym.make("ttr_tasks:TTRPoint-v0"), "examples/point_ttr.yaml")
        >>> obs, info = env.reset(seed=0)
        >>> obs, reward, *_, info = env.step(env.action_space.sample())
        >>> bool(reward == -info["ttr"]), info["reward_original"]
        (True, 0.0)

    Change log:
        0.1.0: added.
    """

    def __init__(
        self,
        env: gym.Env,
        config: str | os.PathLike | dict | BaseModel,
        *,
        ttr: Any = None,
        transform: RewardTransform | None = None,
    ) -> None:
        recorded = {"config": config_source(config)}
        if isinstance(ttr, (str, os.PathLike)):  # a cache key or .npz path is serialisable; an object is not
            recorded["ttr"] = str(ttr)
        RecordConstructorArgs.__init__(self, **recorded)
        gym.Wrapper.__init__(self, env)
        self._setup(config, ttr, transform, env.observation_space)
        self._prev_ttr: float | None = None
        self._prev_state: np.ndarray | None = None
        self._episode = EpisodeSums(part_prefix=PART_PREFIX)
        spaces = getattr(env.observation_space, "spaces", {})
        # a goal env's previous achieved goal goes into each info, for hindsight relabelling (ttr_adapters.relabel)
        self._track_achieved = self.config.goal_conditioned is not None and "achieved_goal" in spaces
        self._achieved: np.ndarray | None = None
        self._bind_step()

    _STEP_FUNCTIONS = ("_read_state", "_phi", "_collided", "_reached_goal", "_reward_one", "_record", "_relabel")

    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any) -> Any:
        """The TTR reward of relabelled goals, as ``GoalEnv.compute_reward`` (batches of goals too): what
        SB3's ``HerReplayBuffer`` calls. See :mod:`ttr_adapters.relabel`.

        Raises:
            ConfigError: the config is not goal-conditioned, or the state cannot be read from the achieved goal.
        """
        if self._relabel is None:
            self._relabel = GoalRelabeller(self)
        return self._relabel(achieved_goal, desired_goal, info)

    def _bind_step(self) -> None:
        """The step's functions, picked once for this config (each is tested against the batched path).

        An event source ``none`` gets no function: its flag is always False.
        """
        self._read_state = self.extract.reader(self.env.observation_space)
        self._phi = self.ttr.one_state_function()
        self._collided = None if self.config.collision_detection.source == "none" else self.detect_collision.single()
        self._reached_goal = None if self.config.goal_detection.source == "none" else self.detect_goal.single()
        self._reward_one = self.transform.step_function(self.gamma, PART_PREFIX)
        self._record = self._episode.recorder()
        self._count_nans = self.reward_fn.nan_policy.mode == "warn"
        self._relabel = None  # built at the first compute_reward

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k not in self._STEP_FUNCTIONS}  # closures: rebuilt

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._bind_step()

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._prev_state = self._read_state(self.env, obs, info)
        self._prev_ttr = self._phi(self._prev_state)[0]
        if self._prev_ttr != self._prev_ttr:  # no value (ttr_adapters.nan_policy)
            self._prev_state, self._prev_ttr = self.reward_fn.nan_policy.one(self._prev_state, self._prev_ttr, None, None)
        self.reward_fn.start_watch.check(self._prev_state[None], [self._prev_ttr])
        self._episode.reset()
        info = dict(info)
        info["ttr"] = self._prev_ttr
        if self._track_achieved:
            self._achieved = np.array(obs["achieved_goal"], dtype=float)
        return obs, info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict]:
        prev_ttr = self._prev_ttr
        if prev_ttr is None:
            raise ResetNeeded("TTRReward: call reset() before step(); the reward needs the state before the step")
        env = self.env
        obs, reward, terminated, truncated, info = env.step(action)
        state = self._read_state(env, obs, info)
        phi, outside = self._phi(state)
        if outside:
            self.reward_fn.grid_watch.check_one(state, outside)
        if phi != phi:  # no value (ttr_adapters.nan_policy): raise, or read as the previous state
            state, phi = self.reward_fn.nan_policy.one(state, phi, self._prev_state, prev_ttr)
        collided = self._collided is not None and self._collided(env, obs, info, state, terminated)
        goal = not collided and self._reached_goal is not None and self._reached_goal(env, obs, info, state, terminated)
        env_reward = float(reward)
        # the transform's step function, its parts keyed "ttr/<part>" (ttr/ttr included); the env's own info keys win
        shaped, parts = self._reward_one(state, self._prev_state, phi, prev_ttr, goal, collided, bool(terminated),
                                         outside, env_reward)
        self._prev_ttr, self._prev_state = phi, state
        info = {**parts, **info, "ttr": phi, "reward_original": env_reward, "reward_shaped": shaped}
        if self._track_achieved:
            info[PREV_KEY], self._achieved = self._achieved, np.array(obs["achieved_goal"], dtype=float)
        if self._count_nans:
            counts = self.reward_fn.nan_policy.counts
            info["ttr/nan_states"] = 0 if counts is None else int(counts[0])
        self._record((shaped, env_reward, parts))
        if terminated or truncated:
            info[EPISODE_KEY] = self._episode.pop()
            self._episode_ended()
        return obs, shaped, terminated, truncated, info


def make_env_from_spec(spec: Any, **overrides: Any) -> gym.Env:
    """The env of a config's ``env`` section (a gymnasium id, ``module:Env-v0`` or ``module:Class``)."""
    env_id = spec.id
    kwargs = {**spec.kwargs, **overrides}
    module, _, name = env_id.partition(":")
    if name and not ("-v" in name or name in gym.registry):
        mod = importlib.import_module(module)
        target = getattr(mod, name, None)
        if isinstance(target, type):
            return target(**kwargs)
    # importing the tasks builds the plugin registry: only when an env is made
    from ttr_tasks import register_tasks

    register_tasks()  # every task package's envs, by id alone ("TTRCar-v0")
    return gym.make(env_id, **kwargs)


def wrap(env: gym.Env | VectorEnv, config: str | os.PathLike | dict | BaseModel, **kwargs: Any) -> Any:
    """Wrap an existing env (single or vector) with the TTR reward of ``config``."""
    if isinstance(env, VectorEnv):
        return TTRRewardVector(env, config, **kwargs)
    return TTRReward(env, config, **kwargs)


def make(config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None, transform: RewardTransform | None = None,
         **env_kwargs: Any) -> gym.Env:
    """Build the env named in ``config["env"]`` and wrap it with the TTR reward.

    Args:
        config: the env-wrapping config.
        ttr: a pinned TTR for :class:`TTRReward` (an artifact, ``.npz`` path or cache key).
        transform: a transform object for :class:`TTRReward` instead of the config's.
        **env_kwargs: passed to the env's constructor, over ``env.kwargs`` of the config.
    """
    cfg = load_env_config(config)
    if cfg.env is None:
        raise ConfigError("config has no 'env' section; add env: {id: ...} or use wrap(env, config)", field="env", value=None)
    return TTRReward(make_env_from_spec(cfg.env, **env_kwargs), config, ttr=ttr, transform=transform)


def wrapper_spec(config: str | os.PathLike | dict | BaseModel) -> WrapperSpec:
    """A ``WrapperSpec`` for ``EnvSpec.additional_wrappers`` (see the module docstring)."""
    return WrapperSpec(name="TTRReward", entry_point="ttr_adapters.gymnasium:TTRReward", kwargs={"config": config_source(config)})
