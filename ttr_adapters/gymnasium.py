"""gymnasium wrappers that replace (or shape) the reward with the TTR reward.

* :class:`TTRReward`: one env; it needs s and s', so it is a ``gymnasium.Wrapper``,
  not a ``RewardWrapper``. It keeps the environment's reward in
  ``info["reward_original"]`` and adds ``info["ttr"]`` and ``info["reward_shaped"]``.
* :class:`TTRRewardVector`: the batched version for ``gymnasium.vector`` envs,
  correct under both autoreset modes.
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
from gymnasium.utils import RecordConstructorArgs
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from pydantic import BaseModel

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.config import EnvTTRConfig, config_source, load_env_config
from ttr_adapters.extract import EventDetector, StateExtractor
from ttr_core.transform import RewardTransform, Transition


class _TTRLogic:
    """Config resolution and event detection shared by both wrappers; rewards come from
    :class:`~ttr_adapters.batch.TTRRewardFunction`."""

    def _setup(self, config: Any, ttr: Any, transform: RewardTransform | None) -> None:
        self.reward_fn = TTRRewardFunction(config, ttr=ttr, transform=transform)
        self.config: EnvTTRConfig = self.reward_fn.config
        self.problem, self.ttr, self.transform = self.reward_fn.problem, self.reward_fn.ttr, self.reward_fn.transform
        self.gamma = self.reward_fn.gamma
        problem = self.problem
        self.extract = StateExtractor(self.config.state, problem.model.state_dim)
        self.detect_goal = EventDetector(self.config.goal_detection, problem.goal, problem.grid, "goal_detection")
        self.detect_collision = EventDetector(
            self.config.collision_detection, problem.obstacles, problem.grid, "collision_detection"
        )

    def _reward(self, env: Any, obs: Any, info: dict, states: np.ndarray, env_reward: np.ndarray,
                terminated: np.ndarray, prev_states: Any, prev_ttr: Any, valid_prev: Any) -> tuple[Any, Any]:
        collided = self.detect_collision(env, obs, info, states, terminated)
        goal = self.detect_goal(env, obs, info, states, terminated, other=collided)
        out = self.reward_fn(
            states, env_reward=env_reward, terminated=terminated, reached_goal=goal, collided=collided,
            prev_states=prev_states, prev_ttr=prev_ttr, valid_prev=valid_prev,
        )  # fmt: skip
        return out, out.parts["ttr"]


class TTRReward(gym.Wrapper, RecordConstructorArgs, _TTRLogic):
    """Replace an env's reward with a TTR-based reward (Eq. (approx_r) by default).

    A vector version of the wrapper exists: :class:`TTRRewardVector`.

    Note:
        The constructor's ``config`` is a YAML path or a dict, and ``ttr`` may be a cache
        key or an ``.npz`` path, so the wrapper is recorded in ``env.spec`` and
        ``gym.make(env.spec)`` rebuilds it. ``ttr`` and ``transform`` also accept objects
        for convenience; those are not serialisable.

    Example:
        >>> import gymnasium as gym, ttr_plugins.envs
        >>> env = TTRReward(gym.make("ttr_plugins.envs:TTRPoint-v0"), "examples/point_ttr.yaml")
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
        self._setup(config, ttr, transform)
        self._prev_ttr: float | None = None
        self._prev_state: np.ndarray | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._prev_state = self.extract(self.env, obs, info)
        self._prev_ttr = self.ttr.evaluate_one(self._prev_state)[0]
        info = dict(info)
        info["ttr"] = self._prev_ttr
        return obs, info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        state = self.extract(self.env, obs, info)
        phi, outside = self.ttr.evaluate_one(state)
        collided = self.detect_collision.one(self.env, obs, info, state, terminated)
        goal = not collided and self.detect_goal.one(self.env, obs, info, state, terminated, other=collided)
        step = Transition(state, phi, goal, collided, float(reward), self._prev_ttr, outside, bool(terminated),
                          self._prev_state)
        shaped, parts = self.transform.single(step, self.gamma)
        self._prev_ttr, self._prev_state = phi, state
        info = dict(info)
        info["ttr"] = phi
        info["reward_original"] = float(reward)
        info["reward_shaped"] = shaped
        for name, value in parts.items():
            info.setdefault(f"ttr/{name}", value)
        return obs, shaped, terminated, truncated, info


class TTRRewardVector(VectorWrapper, _TTRLogic):
    """Batched TTR reward for a ``gymnasium.vector.VectorEnv``.

    It reads ``env.metadata["autoreset_mode"]``:

    * ``NEXT_STEP`` (default): the step after an episode ends only resets that sub-env;
      its reward is the env's own (0) and no shaping is applied.
    * ``SAME_STEP``: the step that ends an episode returns the reset observation; the
      reward uses the real last observation ``info["final_obs"]``.

    Example:
        >>> import gymnasium as gym, ttr_plugins.envs
        >>> envs = gym.make_vec("ttr_plugins.envs:TTRPoint-v0", num_envs=2)
        >>> envs = TTRRewardVector(envs, "examples/point_ttr.yaml")
        >>> _ = envs.reset(seed=0)
        >>> _, rewards, *_, infos = envs.step(envs.action_space.sample())
        >>> bool(np.allclose(rewards, -infos["ttr"]))
        True
    """

    def __init__(self, env: VectorEnv, config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None, transform: RewardTransform | None = None) -> None:
        super().__init__(env)
        self._setup(config, ttr, transform)
        self.autoreset_mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        self._prev_state = None
        self._prev_ttr = None
        self._needs_reset = np.zeros(env.num_envs, dtype=bool)

    def reset(self, *, seed: Any = None, options: dict | None = None) -> tuple[Any, dict]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._prev_state = self.extract(self.env, obs, info, batched=True)
        self._prev_ttr = self.ttr.evaluate(self._prev_state)[0]
        self._needs_reset[:] = False
        return obs, info

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        states = self.extract(self.env, obs, info, batched=True)
        done = np.asarray(terminated) | np.asarray(truncated)
        last_states = states.copy()
        if self.autoreset_mode == AutoresetMode.SAME_STEP and done.any():
            final = info["final_obs"]
            for j in np.flatnonzero(done):
                last_states[j] = self.extract(self.env, final[j], {}, batched=False)
        valid = ~self._needs_reset
        out, phi = self._reward(
            self.env, obs, info, last_states, np.asarray(rewards, dtype=float), np.asarray(terminated),
            self._prev_state, self._prev_ttr, valid,
        )
        shaped = np.where(valid, out.reward, np.asarray(rewards, dtype=float))
        info = dict(info)
        info["ttr"], info["reward_original"], info["reward_shaped"] = phi, np.asarray(rewards, dtype=float), shaped
        # the next step's previous state: the reset state where this step ended an episode (SAME_STEP)
        self._prev_state = states
        self._prev_ttr = self.ttr.evaluate(states)[0] if self.autoreset_mode == AutoresetMode.SAME_STEP else phi
        self._needs_reset = done if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros_like(done)
        return obs, shaped, terminated, truncated, info


def _make_env(spec: Any, **overrides: Any) -> gym.Env:
    env_id = spec.id
    kwargs = {**spec.kwargs, **overrides}
    module, _, name = env_id.partition(":")
    if name and not ("-v" in name or name in gym.registry):
        mod = importlib.import_module(module)
        target = getattr(mod, name, None)
        if isinstance(target, type):
            return target(**kwargs)
    return gym.make(env_id, **kwargs)


def wrap(env: gym.Env | VectorEnv, config: str | os.PathLike | dict | BaseModel, **kwargs: Any) -> Any:
    """Wrap an existing env (single or vector) with the TTR reward of ``config``."""
    if isinstance(env, VectorEnv):
        return TTRRewardVector(env, config, **kwargs)
    return TTRReward(env, config, **kwargs)


def make(config: str | os.PathLike | dict | BaseModel, **env_kwargs: Any) -> gym.Env:
    """Build the env named in ``config["env"]`` and wrap it with the TTR reward."""
    cfg = load_env_config(config)
    if cfg.env is None:
        from ttr_core.errors import ConfigError

        raise ConfigError("config has no 'env' section; add env: {id: ...} or use wrap(env, config)", field="env", value=None)
    return TTRReward(_make_env(cfg.env, **env_kwargs), config)


def wrapper_spec(config: str | os.PathLike | dict | BaseModel) -> WrapperSpec:
    """A ``WrapperSpec`` for ``EnvSpec.additional_wrappers`` (see the module docstring)."""
    return WrapperSpec(name="TTRReward", entry_point="ttr_adapters.gymnasium:TTRReward", kwargs={"config": config_source(config)})
