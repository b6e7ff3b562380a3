"""An rsl-rl ``VecEnv`` over an env stepped as tensors, such as the torch-batched car.

rsl-rl's interface (``rsl_rl.env.VecEnv``): observations as a ``TensorDict`` of groups,
``step`` returning ``(obs, rewards, dones, extras)`` with ``extras["time_outs"]``, and the
env resetting itself inside ``step``. A tensor-stepped env with ``SAME_STEP`` autoreset
(``step_tensors`` returns the reset observation and ``info["final_obs"]``) maps onto it
directly; :class:`~ttr_adapters.rsl_rl.RslRlTTRReward` then adds the TTR reward.

Example:
    >>> import torch
    >>> from ttr_plugins.envs.batched_car import BatchedCarEnv
    >>> env = TensorEnvToRslRl(BatchedCarEnv(num_envs=3, max_episode_steps=1))
    >>> obs, rewards, dones, extras = env.step(torch.zeros(3, 2))
    >>> obs["policy"].shape, dones.tolist(), extras["time_outs"].tolist()
    (torch.Size([3, 13]), [1, 1, 1], [True, True, True])
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

__all__ = ["TensorEnvToRslRl"]


class TensorEnvToRslRl(VecEnv):
    """An rsl-rl VecEnv over an env stepped as tensors, with ``SAME_STEP`` autoreset.

    The env provides ``num_envs``, ``single_action_space``, ``max_episode_steps``,
    ``device``, ``episode_length`` (a long tensor ``(N,)``), ``reset_tensors(seed=)`` and
    ``step_tensors(actions)``, which returns ``(obs, reward, terminated, truncated, info)``
    with ``info["final_obs"]`` (as :class:`~ttr_plugins.envs.batched_car.BatchedCarEnv`).

    Args:
        env: the tensor-stepped env.
        obs_group: the name of its observation in the returned ``TensorDict``.
        cfg: the env config rsl-rl's logger records (a dict).
        seed: seed of the first reset.

    ``extras`` of each step: ``time_outs`` (truncated), ``final_obs`` (a ``TensorDict``),
    every tensor of ``info`` (``terminal_state``, ``is_success``, ``collision``...), and
    ``log["/env/success_rate"]`` over the episodes that ended, where ``info`` has ``is_success``.
    """

    def __init__(self, env: Any, obs_group: str = "policy", cfg: dict | None = None, seed: int | None = None) -> None:
        self.env, self.obs_group = env, obs_group
        self.num_envs = int(env.num_envs)
        self.num_actions = int(np.prod(env.single_action_space.shape))
        self.max_episode_length = int(env.max_episode_steps)
        self.device = env.device
        self.cfg = cfg if cfg is not None else {"env": type(env).__name__}
        self._obs = self._group(env.reset_tensors(seed=seed))

    @property
    def episode_length_buf(self) -> torch.Tensor:
        """Steps into the current episode of each env, ``(N,)`` long (rsl-rl sets it for random starts)."""
        return self.env.episode_length

    @episode_length_buf.setter
    def episode_length_buf(self, value: torch.Tensor) -> None:
        self.env.episode_length.copy_(value.to(self.env.episode_length.dtype).reshape(self.num_envs))

    def _group(self, obs: torch.Tensor) -> TensorDict:
        return TensorDict({self.obs_group: obs}, batch_size=[self.num_envs], device=obs.device)

    def get_observations(self) -> TensorDict:
        return self._obs

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        obs, reward, terminated, truncated, info = self.env.step_tensors(actions)
        dones = terminated | truncated
        extras: dict[str, Any] = {key: value for key, value in info.items()
                                  if not key.startswith("_") and key != "final_obs"}
        extras["time_outs"] = truncated
        extras["final_obs"] = self._group(info["final_obs"])
        if "is_success" in info and bool(dones.any()):
            extras["log"] = {"/env/success_rate": info["is_success"][dones].float()}
        self._obs = self._group(obs)
        return self._obs, reward.float(), dones.long(), extras

    def close(self) -> None:
        close = getattr(self.env, "close", None)
        if close is not None:
            close()
