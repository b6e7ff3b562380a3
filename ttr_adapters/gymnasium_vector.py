"""The TTR reward on a ``gymnasium.vector`` env, under both autoreset modes (re-exported by :mod:`ttr_adapters.gymnasium`).

It gives the same rewards as the single-env :class:`~ttr_adapters.gymnasium.TTRReward`, as arrays
(tested bit for bit for every transform, state source and event source).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from pydantic import BaseModel

from ttr_adapters.episodes import EPISODE_KEY, PART_PREFIX, EpisodeSums
from ttr_adapters.fused_arrays import fused_arrays
from ttr_adapters.wrapper_logic import WrapperLogic
from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import RewardTransform


class TTRRewardVector(VectorWrapper, WrapperLogic):
    """Batched TTR reward for a ``gymnasium.vector.VectorEnv``.

    It reads ``env.metadata["autoreset_mode"]``:

    * ``NEXT_STEP`` (default): the step after an episode ends only resets that sub-env;
      its reward is the env's own (0) and no shaping is applied.
    * ``SAME_STEP``: the step that ends an episode returns the reset observation; the
      reward uses the real last observation ``info["final_obs"]``.

    Example:
        >>> import gymnasium as gym, ttr_tasks
        >>> envs = gym.make_vec("ttr_tasks:TTRPoint-v0", num_envs=2)
        >>> envs = TTRRewardVector(envs, "examples/point_ttr.yaml")
        >>> _ = envs.reset(seed=0)
        >>> _, rewards, *_, infos = envs.step(envs.action_space.sample())
        >>> bool(np.allclose(rewards, -infos["ttr"]))
        True
    """

    def __init__(self, env: VectorEnv, config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None, transform: RewardTransform | None = None) -> None:
        super().__init__(env)
        self._setup(config, ttr, transform, env.single_observation_space)
        self.autoreset_mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        source = self.config.state.source
        if self.autoreset_mode == AutoresetMode.SAME_STEP and source in ("attr", "callable"):
            raise ConfigError(
                f"state.source={source!r} cannot read the last state of an episode under SAME_STEP autoreset (the env "
                "has already reset when the step returns); use source 'obs' or 'info', or a NEXT_STEP vector env",
                field="state.source", value=source,
            )  # fmt: skip
        self._prev_state = None
        self._prev_ttr = None
        self._needs_reset = np.zeros(env.num_envs, dtype=bool)
        self._episode = EpisodeSums(env.num_envs)
        self._fused = fused_arrays(self.reward_fn, env.num_envs)  # the compiled step, where it applies

    def reset(self, *, seed: Any = None, options: dict | None = None) -> tuple[Any, dict]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._prev_state = self.extract(self.env, obs, info, batched=True)
        self._prev_ttr = self.ttr.evaluate(self._prev_state)[0]
        self.reward_fn.start_watch.check(self._prev_state, self._prev_ttr)
        self._needs_reset[:] = False
        self._episode.reset()
        if self._fused is not None:  # its buffers are the previous values from here on
            self._fused.start(self._prev_state, self._prev_ttr)
            self._prev_state, self._prev_ttr = self._fused.prev_states, self._fused.prev_phi
        info = dict(info)
        info["ttr"] = self._prev_ttr
        return obs, info

    def step(self, actions: Any) -> tuple[Any, np.ndarray, np.ndarray, np.ndarray, dict]:
        obs, rewards, terminated, truncated, info = self.env.step(actions)
        states = self.extract(self.env, obs, info, batched=True)
        done = np.asarray(terminated) | np.asarray(truncated)
        last_states, last_info = states, info
        same_step = self.autoreset_mode == AutoresetMode.SAME_STEP
        if same_step and done.any():
            # the returned obs and info are the reset ones: read the step's from final_obs and final_info
            last_states, last_info = states.copy(), _last_info(info, done)
            self._read_final(info["final_obs"], last_info, done, last_states)
        original = np.asarray(rewards, dtype=float)
        result = None
        if self._fused is not None:  # the compiled step (ttr_adapters.fused_arrays); None: a NaN state
            result = self._fused_step(obs, last_info, states, last_states, done, truncated, terminated, original)
        if result is None:
            result = self._general_step(obs, last_info, states, last_states, done, terminated, original)
        shaped, phi, parts, totals = result
        info = dict(info)
        info["ttr"], info["reward_original"], info["reward_shaped"] = phi, original, shaped
        for name, value in parts.items():
            info[PART_PREFIX + name] = value
        if done.any():
            info[EPISODE_KEY], info[f"_{EPISODE_KEY}"] = totals, done.copy()
            self._episode_ended()
        self._needs_reset = done if self.autoreset_mode == AutoresetMode.NEXT_STEP else np.zeros_like(done)
        return obs, shaped, terminated, truncated, info

    def _read_final(self, final: Any, info: dict, done: np.ndarray, last_states: np.ndarray) -> None:
        """Write the state of each done env's ``final_obs`` into ``last_states`` ``(N, n)``: in one batched read
        where ``final`` is a numeric array (a batched simulator's), else env by env (an object array of
        observations, as ``SyncVectorEnv`` gives)."""
        rows = np.flatnonzero(done)
        columns = {k: v for k, v in info.items() if isinstance(v, np.ndarray) and v.shape[:1] == done.shape}
        if isinstance(final, np.ndarray) and final.dtype != object:
            last_states[rows] = self.extract(self.env, final[rows], {k: v[rows] for k, v in columns.items()},
                                             batched=True)
            return
        for j in rows:
            last_states[j] = self.extract(self.env, final[j], {k: v[j] for k, v in columns.items()}, batched=False)

    def _fused_step(self, obs: Any, info: dict, states: np.ndarray, last_states: np.ndarray, done: np.ndarray,
                    truncated: Any, terminated: Any, original: np.ndarray) -> tuple | None:
        """The step in compiled code: ``(shaped, phi, parts, totals)``, or None where a state has no TTR value."""
        goal, collided = self._events(self.env, obs, info, last_states, np.asarray(terminated))
        same_step = self.autoreset_mode == AutoresetMode.SAME_STEP
        time_outs = np.asarray(truncated) & ~np.asarray(terminated)  # the kernel's: it ended by its time limit alone
        out = self._fused.step(states, last_states if same_step and done.any() else None, done, time_outs, goal,
                               collided, original, reset_known=same_step,
                               skip=None if same_step else self._needs_reset)  # fmt: skip
        if out is None:
            return None
        totals = {}
        if done.any():
            for name, column in zip(self._fused.sum_names, out.totals, strict=True):
                totals[name] = np.zeros(len(done))
                totals[name][done] = column
        parts = {name: value.copy() for name, value in out.parts.items()}
        return out.reward.copy(), out.phi.copy(), parts, totals

    def _general_step(self, obs: Any, info: dict, states: np.ndarray, last_states: np.ndarray, done: np.ndarray,
                      terminated: Any, original: np.ndarray) -> tuple:
        """The step by :class:`~ttr_adapters.batch.TTRRewardFunction`: ``(shaped, phi, parts, totals)``."""
        valid = ~self._needs_reset
        out, phi = self._reward(self.env, obs, info, last_states, original, np.asarray(terminated),
                                self._prev_state, self._prev_ttr, valid)  # fmt: skip
        shaped = np.where(valid, out.reward, original)
        parts = {name: np.where(valid, np.asarray(value, dtype=float), 0.0) for name, value in out.parts.items()}
        # a NEXT_STEP reset step belongs to no episode: it adds nothing to the sums
        self._episode.add(np.where(valid, shaped, 0.0), np.where(valid, original, 0.0), parts)
        totals = self._episode.pop_done(done) if done.any() else {}
        # the next step's previous state: the reset state where this step ended an episode (SAME_STEP)
        self._prev_state = states
        self._prev_ttr = self.ttr.evaluate(states)[0] if self.autoreset_mode == AutoresetMode.SAME_STEP else phi
        return shaped, phi, parts, totals


def _last_info(info: dict, done: np.ndarray) -> dict:
    """``info`` with the values of ``info["final_info"]`` for the envs that are ``done`` (SAME_STEP)."""
    final = info.get("final_info")
    if not isinstance(final, dict):
        return info
    merged = dict(info)
    for key, value in final.items():
        if key.startswith("_"):
            continue
        value = np.asarray(value)
        mask = done & np.asarray(final.get(f"_{key}", done), dtype=bool)
        base = np.array(info[key], copy=True) if key in info else np.zeros_like(value)
        base[mask] = value[mask]
        merged[key] = base
    return merged
