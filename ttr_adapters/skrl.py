"""skrl adapter: a tensor env with the TTR reward, as skrl's torch ``Wrapper`` (Isaac Lab's other learner).

:class:`SkrlTTREnv` presents a tensor-stepped env (:class:`~ttr_adapters.rsl_rl_vecenv.TensorEnv`,
such as the torch-batched car) to skrl's agents and trainers, with its reward replaced by the
TTR reward of a config. The reward path is the rsl-rl adapter's
(:class:`~ttr_adapters.rsl_rl.RslRlTTRReward`: on the CPU the compiled kernel, on a GPU the
torch path), so both learners see the same rewards; this module only maps the API:

* ``reset() -> (obs, info)`` and ``step(actions) -> (obs, reward, terminated, truncated, info)``,
  each ``(N, k)`` or ``(N, 1)`` on the env's device, as skrl's vectorized envs return them;
  ``terminated`` is ``done and not time_out``, ``truncated`` the time-outs;
* ``info`` holds the env's extras (``final_obs``, ``terminal_state``, ``ttr``,
  ``reward_original``) and, when episodes end, ``episode``/``log`` with the TTR episode sums
  (``/ttr/ep_shaped``, ...), which skrl's trainers log;
* ``observation_space`` and ``action_space`` are one env's (``single_*_space``).

Example:
    >>> import torch
    >>> from ttr_tasks.batched_car import BatchedCarEnv
    >>> env = SkrlTTREnv(BatchedCarEnv(num_envs=4), "examples/car_rsl_rl.yaml")
    >>> obs, info = env.reset()
    >>> obs, reward, terminated, truncated, info = env.step(torch.zeros(4, 2))
    >>> obs.shape, reward.shape, terminated.dtype
    (torch.Size([4, 13]), torch.Size([4, 1]), torch.bool)
"""

from __future__ import annotations

import os
from typing import Any

import torch
from pydantic import BaseModel
from skrl.envs.wrappers.torch.base import Wrapper

from ttr_adapters.rsl_rl import RslRlTTRReward
from ttr_adapters.rsl_rl_vecenv import TensorEnvToRslRl
from ttr_core.runtime.transform import RewardTransform

__all__ = ["SkrlTTREnv"]


class SkrlTTREnv(Wrapper):
    """A tensor env with the TTR reward of ``config``, as a skrl torch ``Wrapper``.

    Args:
        env: a tensor env (:class:`~ttr_adapters.rsl_rl_vecenv.TensorEnv`); checked when wrapped.
        config: the env-wrapping config, as for :class:`~ttr_adapters.rsl_rl.RslRlTTRReward`
            (the state from the observation group ``policy``, or from ``extras``).
        ttr: a pinned TTR, as there.
        transform: a transform instance, as there.
        seed: seed of the first reset.
    """

    def __init__(self, env: Any, config: str | os.PathLike | dict | BaseModel, *, ttr: Any = None,
                 transform: RewardTransform | None = None, seed: int | None = None) -> None:
        self.tensor_env = env
        self.vec_env = RslRlTTRReward(TensorEnvToRslRl(env, seed=seed), config, ttr=ttr, transform=transform)
        super().__init__(env)

    @property
    def observation_space(self) -> Any:
        return self.tensor_env.single_observation_space

    @property
    def action_space(self) -> Any:
        return self.tensor_env.single_action_space

    @property
    def num_envs(self) -> int:
        return self.vec_env.num_envs

    def reset(self) -> tuple[torch.Tensor, dict[str, Any]]:
        """The current observations ``(N, k)`` (the env resets itself inside ``step``) and an empty info."""
        return self.vec_env.get_observations()[self.vec_env.env.obs_group], {}

    def step(self, actions: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor, Any]:
        obs, rewards, dones, extras = self.vec_env.step(actions)
        n = self.vec_env.num_envs
        done = dones.reshape(n).to(torch.bool)
        time_outs = extras.get("time_outs")
        truncated = time_outs.reshape(n).to(torch.bool) if time_outs is not None else torch.zeros_like(done)
        terminated = done & ~truncated
        return (obs[self.vec_env.env.obs_group], rewards.reshape(n, 1), terminated.reshape(n, 1),
                truncated.reshape(n, 1), extras)

    def state(self) -> torch.Tensor | None:
        return None

    def render(self, *args: Any, **kwargs: Any) -> Any:
        return None

    def close(self) -> None:
        self.vec_env.close()
