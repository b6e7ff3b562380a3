"""Stable-Baselines3 adapters: the TTR reward on any SB3 ``VecEnv``, and batched simulators as SB3 VecEnvs.

* :class:`VecTTRReward`: a ``VecEnvWrapper`` that replaces (or shapes) the reward of any
  SB3 VecEnv, batched over its envs. For an env that is done it reads the real last
  observation from ``infos[i]["terminal_observation"]``. It must sit *inside*
  ``VecNormalize``: ``VecNormalize(VecTTRReward(venv, cfg))``.
* :class:`VectorEnvToSB3`: an SB3 ``VecEnv`` over a ``gymnasium.vector.VectorEnv`` with
  ``SAME_STEP`` autoreset, such as :class:`~ttr_tasks.batched_car.BatchedCarEnv`.
* :class:`TTRLoggerCallback`: logs the episode means of the shaped reward, the original
  reward and every reward part to the SB3 logger (``ttr/ep_shaped_mean``, ...).

Example:
    >>> from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    >>> import gymnasium as gym, ttr_tasks
    >>> venv = DummyVecEnv([lambda: gym.make("ttr_tasks:TTRPoint-v0")] * 2)
    >>> venv = VecNormalize(VecTTRReward(venv, "examples/point_ttr.yaml"))
    >>> _ = venv.reset()
    >>> _, rewards, dones, infos = venv.step(np.zeros((2, 2), dtype=np.float32))
    >>> sorted(k for k in infos[0] if k.startswith(("ttr", "reward")))
    ['reward_original', 'ttr']
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from pydantic import BaseModel
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper, VecNormalize

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.episodes import EPISODE_KEY, EpisodeSums
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import StateExtractor
from ttr_adapters.fused_arrays import fused_arrays
from ttr_adapters.sb3_vector_env import VectorEnvToSB3
from ttr_adapters.state_checks import check_expression_names, check_observation_indices
from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import RewardTransform

__all__ = ["EPISODE_KEY", "TTRLoggerCallback", "VecTTRReward", "VectorEnvToSB3"]

#: reward parts written under their own info key, not again as ``ttr/<part>``
OWN_KEYS = frozenset({"ttr", "reward_original"})


def _find_wrapper(venv: Any, kind: type) -> Any:
    while venv is not None:
        if isinstance(venv, kind):
            return venv
        venv = getattr(venv, "venv", None)
    return None


class VecTTRReward(VecEnvWrapper):
    """Replace the reward of an SB3 VecEnv with the TTR reward of ``config``, for all envs at once.

    Args:
        venv: any SB3 VecEnv (``DummyVecEnv``, ``SubprocVecEnv``, :class:`VectorEnvToSB3`).
        config: YAML path, dict or validated config (the ``env`` section is ignored). The
            state comes from the observation (``state.source: obs``) or from each env's
            info (``source: info``); events from info keys, the TTR sets or termination.
        ttr: a TTR artifact, ``.npz`` path or cache key instead of the config's solve.
        transform: a transform instance instead of the config's ``transform`` section.

    Raises:
        ConfigError: ``venv`` already contains a ``VecNormalize`` (the reward would read
            normalized observations), or the state source cannot be read from a VecEnv.
    """

    def __init__(self, venv: VecEnv, config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None,
                 transform: RewardTransform | None = None) -> None:
        if _find_wrapper(venv, VecNormalize) is not None:
            raise ConfigError(
                "VecTTRReward must sit inside VecNormalize, not outside it (it would read normalized "
                "observations): write VecNormalize(VecTTRReward(venv, config))",
                field="venv", value=type(venv).__name__,
            )  # fmt: skip
        super().__init__(venv)
        self.reward_fn = TTRRewardFunction(config, ttr=ttr, transform=transform)
        self.config = self.reward_fn.config
        if self.config.state.source not in ("obs", "info", "expression"):
            raise ConfigError(
                f"state.source={self.config.state.source!r} cannot be read from an SB3 VecEnv; use 'obs', 'info' or "
                "'expression' "
                "(or the gymnasium wrapper ttr_adapters.TTRReward inside each env)",
                field="state.source", value=self.config.state.source,
            )  # fmt: skip
        check_observation_indices(self.config.state, venv.observation_space)
        check_expression_names(self.config.state, self.config.goal_conditioned, venv.observation_space,
                               step_names=("obs",))
        problem = self.reward_fn.problem
        self.extract = StateExtractor(self.config.state, problem.model.state_dim, self.config.goal_conditioned)
        self.detectors = {
            which: EventDetector(getattr(self.config, which), region, problem.grid, which, self.config.strict)
            for which, region in (("goal_detection", self.reward_fn.goal_set),
                                  ("collision_detection", problem.obstacles))
        }
        self._prev_states: np.ndarray | None = None
        self._prev_ttr: np.ndarray | None = None
        self._episode = EpisodeSums(venv.num_envs)
        self._fused = fused_arrays(self.reward_fn, venv.num_envs)  # the compiled step, where it applies
        self._vector_venv = isinstance(venv, VectorEnvToSB3)  # its step's info arrays can be read whole

    # -- helpers -----------------------------------------------------------------------------
    def _states(self, obs: Any, infos: list[dict] | None) -> np.ndarray:
        if self.config.state.source == "info":
            key = self.config.state.key
            return self.extract(None, obs, {key: np.stack([np.asarray(i[key], float) for i in infos])}, batched=True)
        return self.extract(None, obs, {}, batched=True)

    def _flags(self, which: str, obs: Any, states: np.ndarray, infos: list[dict], terminated: np.ndarray,
               other: np.ndarray | None = None) -> np.ndarray:
        # the wrapped VectorEnvToSB3's info arrays, where it is the env directly below: read whole
        columns = self.venv.vector_info if self._vector_venv else None
        return self.detectors[which].from_infos(obs, infos, states, terminated, other, columns)

    # -- VecEnv API ---------------------------------------------------------------------------
    def reset(self) -> Any:
        obs = self.venv.reset()
        self._prev_states = self._states(obs, self.venv.reset_infos if self.config.state.source == "info" else None)
        self._prev_ttr = self.reward_fn.ttr.evaluate(self._prev_states)[0]
        self.reward_fn.start_watch.check(self._prev_states, self._prev_ttr)
        self._episode.reset()
        if self._fused is not None:  # its buffers are the previous values from here on
            self._fused.start(self._prev_states, self._prev_ttr)
            self._prev_states, self._prev_ttr = self._fused.prev_states, self._fused.prev_phi
        return obs

    def step_wait(self) -> tuple[Any, np.ndarray, np.ndarray, list[dict]]:
        obs, rewards, dones, infos = self.venv.step_wait()
        done = np.asarray(dones, dtype=bool)
        done_index = np.flatnonzero(done)
        last_obs = _with_terminal_observations(obs, infos, done_index) if len(done_index) else obs
        states = self._states(last_obs, infos)
        truncated = self.venv.time_limit if self._vector_venv else None
        if truncated is None:
            truncated = np.fromiter((bool(info.get("TimeLimit.truncated", False)) for info in infos), dtype=bool,
                                    count=len(infos))
        terminated = done & ~truncated
        collided = self._flags("collision_detection", last_obs, states, infos, terminated)
        goal = self._flags("goal_detection", last_obs, states, infos, terminated, other=collided)
        env_reward = np.asarray(rewards, dtype=float)
        result = None
        if self._fused is not None:  # the compiled step (ttr_adapters.fused_arrays); None: a NaN state
            result = self._fused_step(obs, infos, states, done, truncated, goal, collided, env_reward)
        if result is None:
            result = self._general_step(obs, infos, states, done, terminated, goal, collided, env_reward)
        shaped, parts, totals = result
        # one info dict per env is SB3's API; fill them from Python lists (one C loop per column).
        # The parts with keys of their own (ttr, reward_original) are written once, as the
        # one-env wrapper does: at 1,024 envs each key costs about 60 us a step
        keys = ["ttr", "reward_original", *(f"ttr/{name}" for name in parts if name not in OWN_KEYS)]
        columns = [parts["ttr"].tolist(), env_reward.tolist(),
                   *(value.tolist() for name, value in parts.items() if name not in OWN_KEYS)]
        for key, column in zip(keys, columns, strict=True):  # column by column: 3.5x faster than a dict update per env
            for info, value in zip(infos, column, strict=True):
                info[key] = value
        if len(done_index):
            for i, episode in zip(done_index, totals, strict=True):
                infos[i][EPISODE_KEY] = episode
            for detector in self.detectors.values():
                detector.episode_ended()
        return obs, shaped, dones, infos

    def _fused_step(self, obs: Any, infos: list[dict], states: np.ndarray, done: np.ndarray, truncated: np.ndarray,
                    goal: Any, collided: Any, env_reward: np.ndarray) -> tuple | None:
        """The step in compiled code: ``(shaped, parts, totals)``, or None where a state has no TTR value."""
        reset_states = self._states(obs, infos) if done.any() else states  # the next step's previous states
        fused = self._fused
        out = fused.step(reset_states, states if done.any() else None, done, truncated, goal, collided, env_reward,
                         reset_known=True)
        if out is None:
            return None
        names = fused.sum_names
        totals = [dict(zip(names, row, strict=True)) for row in out.totals.T.tolist()]  # Python floats
        return np.asarray(out.reward, dtype=np.float32), {**out.parts, "reward_original": env_reward}, totals

    def _general_step(self, obs: Any, infos: list[dict], states: np.ndarray, done: np.ndarray,
                      terminated: np.ndarray, goal: Any, collided: Any, env_reward: np.ndarray) -> tuple:
        """The step by :class:`~ttr_adapters.batch.TTRRewardFunction`: ``(shaped, parts, totals)``."""
        out = self.reward_fn(
            states, env_reward=env_reward, terminated=terminated, reached_goal=goal, collided=collided,
            prev_states=self._prev_states, prev_ttr=self._prev_ttr, valid_prev=np.ones(len(states), dtype=bool),
        )  # fmt: skip
        shaped = np.asarray(out.reward, dtype=np.float32)
        parts = {name: np.asarray(value, dtype=float) for name, value in out.parts.items()}
        parts.setdefault("reward_original", env_reward)
        self._episode.add(shaped.astype(float), env_reward, parts)
        done_index = np.flatnonzero(done)
        totals = []
        if len(done_index):
            ended = self._episode.pop_done(done)
            totals = [{name: float(total[i]) for name, total in ended.items()} for i in done_index]
        # the next step's previous state: this step's observation (the reset one where done),
        # whose phi is this step's except where an env was reset
        self._prev_states, self._prev_ttr = states, parts["ttr"]
        if len(done_index):
            self._prev_states = self._states(obs, infos)
            self._prev_ttr = parts["ttr"].copy()
            self._prev_ttr[done_index] = self.reward_fn.ttr.evaluate(self._prev_states[done_index])[0]
        return shaped, parts, totals

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state.pop("venv", None)
        state.pop("class_attributes", None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    def set_venv(self, venv: VecEnv) -> None:
        """Attach the wrapped VecEnv after unpickling (as ``VecNormalize.set_venv``)."""
        VecEnvWrapper.__init__(self, venv)


class TTRLoggerCallback(BaseCallback):
    """Logs, per rollout, the mean episode sums of every reward term of :class:`VecTTRReward`.

    Keys: ``ttr/ep_shaped_mean``, ``ttr/ep_original_mean`` and ``ttr/ep_<part>_mean`` for
    each reward part (``ttr``, ``distance``, ``shaping``...), over the episodes that ended
    since the last rollout; the same wherever ``Monitor`` sits.
    """

    def __init__(self, verbose: int = 0) -> None:
        super().__init__(verbose)
        self._episodes: list[dict[str, float]] = []

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", []):
            if EPISODE_KEY in info:
                self._episodes.append(info[EPISODE_KEY])
        return True

    def _on_rollout_end(self) -> None:
        if not self._episodes:
            return
        for name in self._episodes[0]:
            self.logger.record(f"ttr/ep_{name.replace('/', '_')}_mean", float(np.mean([e[name] for e in self._episodes])))
        self._episodes = []


def _with_terminal_observations(obs: Any, infos: list[dict], done_index: np.ndarray) -> Any:
    """The step's observations with each finished env's real last one (``terminal_observation``);
    a Dict observation key by key."""
    if isinstance(obs, dict):
        last = {key: np.array(value, copy=True) for key, value in obs.items()}
        for i in done_index:
            for key in last:
                last[key][i] = infos[i]["terminal_observation"][key]
        return last
    last = np.array(obs, copy=True)
    for i in done_index:
        last[i] = infos[i]["terminal_observation"]
    return last
