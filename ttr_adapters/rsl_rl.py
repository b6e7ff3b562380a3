"""rsl-rl adapters: the TTR reward on any rsl-rl ``VecEnv``, and tensor-stepped envs as rsl-rl VecEnvs.

* :class:`RslRlTTRReward`: an ``rsl_rl.env.VecEnv`` around any rsl-rl VecEnv whose reward it
  replaces (or shapes) with the TTR reward of a config, batched over all envs on the env's
  device. ``extras["time_outs"]`` passes through untouched; the episode sums of the
  shaped reward, the original one and every reward part go to ``extras["log"]`` under
  ``/ttr/...`` (into ``extras["episode"]`` when the env reports there), which
  ``OnPolicyRunner`` writes to TensorBoard.
* :class:`~ttr_adapters.rsl_rl_vecenv.TensorEnvToRslRl` (re-exported here): an rsl-rl
  VecEnv over an env stepped as tensors (``reset_tensors`` / ``step_tensors`` with
  ``SAME_STEP`` autoreset), such as :class:`~ttr_tasks.batched_car.BatchedCarEnv`.

**The last state of an episode.** rsl-rl's ``step`` returns the observation after the
reset for an env whose episode ended. The wrapper reads the state that ended it, in order:
``extras["final_obs"]`` (rsl-rl's own key for the observation before the reset; the state
is read from it as from the observation), or ``extras["terminal_state"]`` (``(N, n)``, the
low-dimensional state after the step of every env, before any reset: the convention of
this project's envs). An env with neither gets a :class:`~ttr_core.errors.ConfigError` at
the first episode end, unless ``missing_terminal="previous"``: then the state before the
last step stands in for it (goal and collision flags still come from the config's event
sources), which underestimates the progress of that one step.

On the CPU the whole reward runs in compiled code on the tensors' memory
(:mod:`ttr_adapters.rsl_rl_fused`), for the built-in transforms; on other devices the torch
interpolation and the transform's formula run on the device.

Example:
    >>> import torch
    >>> from ttr_tasks.batched_car import BatchedCarEnv
    >>> env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=4)), "examples/car_rsl_rl.yaml")
    >>> obs, rewards, dones, extras = env.step(torch.zeros(4, 2))   # standing still: no progress
    >>> rewards.shape, round(float(rewards.abs().max()), 3), extras["ttr"].shape
    (torch.Size([4]), 0.0, torch.Size([4]))
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import torch
from pydantic import BaseModel
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.config import load_env_config
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import StateExtractor, state_columns
from ttr_adapters.rsl_rl_fused import fused_stepper
from ttr_adapters.rsl_rl_vecenv import TensorEnvToRslRl
from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import RewardTransform

__all__ = ["RslRlTTRReward", "TensorEnvToRslRl"]

MISSING_TERMINAL = ("error", "previous")


class RslRlTTRReward(VecEnv):
    """Replace the reward of an rsl-rl VecEnv with the TTR reward of ``config``, on the env's device.

    Args:
        env: any ``rsl_rl.env.VecEnv``.
        config: YAML path, dict or validated config (the ``env`` section is ignored). The
            state comes from an observation group (``state: {source: obs, key: <group>,
            indices: [...]}``) or from ``extras[key]`` (``source: info``, such as
            ``terminal_state``); goal and collision flags from ``extras`` keys
            (``source: info``), the TTR sets, or termination (``time_outs`` are not).
        ttr: a TTR artifact, ``.npz`` path or cache key instead of the config's solve.
        transform: a transform instance instead of the config's ``transform`` section.
        missing_terminal: ``"error"`` (the default) or ``"previous"``: what to do for an
            episode end when the env gives neither ``final_obs`` nor ``terminal_state``
            (module docstring).

    Raises:
        ConfigError: the state source cannot be read from an rsl-rl env, the observation
            group or the indices do not fit the observation, or ``missing_terminal`` is unknown.
    """

    def __init__(self, env: VecEnv, config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None,
                 transform: RewardTransform | None = None, missing_terminal: str = "error") -> None:
        if missing_terminal not in MISSING_TERMINAL:
            raise ConfigError(f"missing_terminal={missing_terminal!r} is not one of {MISSING_TERMINAL}",
                              field="missing_terminal", value=missing_terminal)
        self.env, self.missing_terminal = env, missing_terminal
        if load_env_config(config).goal_conditioned is not None:  # before anything is solved
            raise ConfigError("goal_conditioned is not read by RslRlTTRReward: put the state relative to the goal in "
                              "an observation group (or in extras) and point state.key at it",
                              field="goal_conditioned", value="set")
        self.reward_fn = TTRRewardFunction(config, ttr=ttr, transform=transform)
        self.config = self.reward_fn.config
        self.num_envs, self.num_actions = env.num_envs, env.num_actions
        self.max_episode_length, self.device, self.cfg = env.max_episode_length, env.device, env.cfg
        self._state_dim = self.reward_fn.problem.model.state_dim
        problem = self.reward_fn.problem
        self.detectors = {which: EventDetector(getattr(self.config, which), region, problem.grid, which)
                          for which, region in (("goal_detection", self.reward_fn.goal_set),
                                                ("collision_detection", problem.obstacles))}
        self.extract = StateExtractor(self.config.state, self._state_dim)
        columns = state_columns(self.config.state)
        self._index = torch.as_tensor(columns, dtype=torch.long) if isinstance(columns, list) else columns
        self._prev_states = self._check_source(self.env.get_observations())
        self._prev_ttr = self._phi(self._prev_states)
        if self.config.state.source == "obs":  # an info state has no value before the first step's extras
            self.reward_fn.start_watch.check(self._prev_states, self._prev_ttr)
        self._prev_valid = torch.full((self.num_envs,), self.config.state.source == "obs", dtype=torch.bool,
                                      device=self._prev_states.device)  # no extras before the first step
        self._sums: torch.Tensor | None = None
        self._sum_names: list[str] = []
        self._fused = fused_stepper(self)  # the compiled step on the CPU, where it applies (rsl_rl_fused)

    # -- forwarded attributes -----------------------------------------------------------------
    @property
    def episode_length_buf(self) -> torch.Tensor:
        return self.env.episode_length_buf

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        self.env.episode_length_buf = value

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name == "env":
            raise AttributeError(name)
        return getattr(self.env, name)

    def get_observations(self) -> TensorDict:
        return self.env.get_observations()

    def close(self) -> None:
        close = getattr(self.env, "close", None)
        if close is not None:
            close()

    # -- states ----------------------------------------------------------------------------------
    def _check_source(self, obs: TensorDict) -> torch.Tensor:
        """Check the ``state`` section against the env's first observation; the state ``(N, n)`` where readable."""
        spec = self.config.state
        if spec.source == "info":  # no extras before the first step: checked at the first step
            return torch.zeros((self.num_envs, self._state_dim), device=self.device)
        if spec.source != "obs":  # attr, callable, expression: the state reader refuses them for tensor envs
            self.extract.read_tensors(obs, {})
        groups = list(obs.keys())
        self._group_key = spec.key if spec.key is not None else (groups[0] if len(groups) == 1 else None)
        if self._group_key not in groups:
            raise ConfigError(f"state.key: {spec.key!r} is not an observation group of the env (groups: {groups}); "
                              "name the group that holds the state", field="state.key", value=spec.key)
        width = obs[self._group_key].shape[-1]
        columns = list(range(width))[self._index] if isinstance(self._index, slice) else spec.indices
        if columns is not None and any(not -width <= c < width for c in columns):
            raise ConfigError(f"state.indices: {spec.indices or spec.slice} do not fit the observation group "
                              f"{self._group_key!r} of width {width}", field="state.indices",
                              value=spec.indices or spec.slice)  # fmt: skip
        if (len(columns) if columns is not None else width) != self._state_dim:
            raise ConfigError(f"state: the state read from group {self._group_key!r} has width "
                              f"{len(columns) if columns is not None else width}; the TTR model needs "
                              f"{self._state_dim}. Fix state.indices / state.slice", field="state.indices",
                              value=spec.indices or spec.slice)  # fmt: skip
        return self._read(obs)

    def _read(self, obs: TensorDict) -> torch.Tensor:
        """The state ``(N, n)`` in an observation ``TensorDict``, as the config's ``state`` section says."""
        return self.extract.read_tensors(obs, {}, self._group_key)

    def _states_after(self, obs: TensorDict, extras: dict, done: torch.Tensor) -> torch.Tensor:
        """The state after the step of every env, before its reset, ``(N, n)``."""
        spec = self.config.state
        if spec.source == "info":  # the state after the step, before any reset
            return self.extract.read_tensors(obs, extras)
        states = self._read(obs)
        if not bool(done.any()):
            return states
        states = states.clone()
        if "final_obs" in extras:
            states[done] = self._read(extras["final_obs"])[done].to(states.dtype)
        elif "terminal_state" in extras:
            states[done] = extras["terminal_state"][done].to(states.dtype)
        elif self.missing_terminal == "previous":
            states[done] = self._prev_states[done].to(states.dtype)
        else:
            raise self.missing_terminal_error()
        return states

    def missing_terminal_error(self) -> ConfigError:
        """The error of an episode end with no final state (module docstring)."""
        return ConfigError(
            "the env ended an episode but gave neither extras['final_obs'] nor extras['terminal_state'], so the "
            "state that ended it is unknown; add one of them to the env's step, or wrap with "
            "missing_terminal='previous' to use the state before the step", field="missing_terminal",
            value=self.missing_terminal,
        )  # fmt: skip

    def _flags(self, which: str, states: torch.Tensor, extras: dict, terminated: torch.Tensor,
               other: torch.Tensor | None = None) -> Any:
        """Goal or collision flags ``(N,)``; None where :class:`TTRRewardFunction` tests its own set."""
        detector = self.detectors[which]
        return None if detector.tests_own_set else detector.from_tensors(extras, states, terminated, other)

    def _phi(self, states: torch.Tensor) -> torch.Tensor:
        """phi of ``states`` ``(K, n)``, float32 ``(K,)`` on their device."""
        if states.device.type == "cpu":
            return torch.from_numpy(self.reward_fn.ttr.evaluate(states.detach().numpy())[0].astype(np.float32))
        return self.reward_fn.ttr.evaluate(states)[0].float()

    # -- step ------------------------------------------------------------------------------------
    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        obs, rewards, dones, extras = self.env.step(actions)
        if self._fused is not None:
            shaped = self._fused.step(obs, rewards, dones, extras)
            if shaped is not None:
                return obs, shaped, dones, extras
        done = dones.reshape(self.num_envs).bool()
        time_outs = extras.get("time_outs")
        terminated = done & ~time_outs.reshape(self.num_envs).bool() if time_outs is not None else done
        states = self._states_after(obs, extras, done)
        collided = self._flags("collision_detection", states, extras, terminated)
        goal = self._flags("goal_detection", states, extras, terminated, other=collided)  # a collision also terminates
        parts = self._reward(states, rewards, terminated, goal, collided)
        shaped = parts.pop("shaped")
        extras["ttr"] = parts["ttr"]
        extras["reward_original"] = rewards
        self._log_episodes(extras, done, shaped, rewards, parts)
        self._prev_states, self._prev_ttr, self._prev_valid = states, parts["ttr"].clone(), torch.ones_like(done)
        if bool(done.any()):
            if self.config.state.source == "obs":  # a done env's next step starts from its reset observation
                self._prev_states = self._read(obs)
                self._prev_ttr[done] = self._phi(self._prev_states[done])
            else:  # the reset state of a done env is not in extras: no previous state for its next step
                self._prev_valid = ~done
        return obs, shaped, dones, extras

    def _reward(self, states: torch.Tensor, rewards: torch.Tensor, terminated: torch.Tensor, goal: Any,
                collided: Any) -> dict[str, torch.Tensor]:
        """The TTR reward and its parts, float32 on the env's device (numpy kernels on CPU memory)."""
        on_host = states.device.type == "cpu"
        convert = (lambda t: None if t is None else t.detach().numpy()) if on_host else (lambda t: t)
        out = self.reward_fn(
            convert(states), env_reward=convert(rewards.float()), terminated=convert(terminated),
            reached_goal=convert(goal), collided=convert(collided), prev_states=convert(self._prev_states),
            prev_ttr=convert(self._prev_ttr), valid_prev=convert(self._prev_valid),
        )  # fmt: skip
        back = (lambda a: torch.from_numpy(np.asarray(a, dtype=np.float32))) if on_host else (lambda a: a.float())
        parts = {name: back(value) for name, value in out.parts.items()}
        parts["shaped"] = back(out.reward)
        return parts

    def _log_episodes(self, extras: dict, done: torch.Tensor, shaped: torch.Tensor, original: torch.Tensor,
                      parts: dict[str, torch.Tensor]) -> None:
        """Add this step to the episode sums; write the sums of the episodes that ended to the log."""
        names = ["shaped", "original", *(name for name in parts if name != "reward_original")]
        step = torch.stack([shaped, original.to(shaped.dtype), *(parts[name] for name in names[2:])])  # (T, N)
        if self._sums is None or self._sums.shape != step.shape:
            self._sums, self._sum_names = torch.zeros_like(step), names
        self._sums += step
        if bool(done.any()):
            self._write_ended(extras, done)

    def _write_ended(self, extras: dict, done: torch.Tensor) -> None:
        """Write the episode sums of the envs that ended (``done``, bool ``(N,)``) to the log; reset them."""
        ended = self._sums[:, done]
        self._sums[:, done] = 0.0
        target = extras.setdefault("episode" if "episode" in extras else "log", {})
        for name, total in zip(self._sum_names, ended, strict=True):
            target[f"/ttr/ep_{name}"] = total
