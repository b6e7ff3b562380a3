"""An rsl-rl ``VecEnv`` over an env stepped as tensors, such as the torch-batched car.

rsl-rl's interface (``rsl_rl.env.VecEnv``): observations as a ``TensorDict`` of groups,
``step`` returning ``(obs, rewards, dones, extras)`` with ``extras["time_outs"]``, and the
env resetting itself inside ``step``. A tensor-stepped env with ``SAME_STEP`` autoreset
(``step_tensors`` returns the reset observation and ``info["final_obs"]``) maps onto it
directly; :class:`~ttr_adapters.rsl_rl.RslRlTTRReward` then adds the TTR reward.

Example:
    >>> import torch
    >>> from ttr_tasks.batched_car import BatchedCarEnv
    >>> env = TensorEnvToRslRl(BatchedCarEnv(num_envs=3, max_episode_steps=1))
    >>> obs, rewards, dones, extras = env.step(torch.zeros(3, 2))
    >>> obs["policy"].shape, dones.tolist(), extras["time_outs"].tolist()
    (torch.Size([3, 13]), [1, 1, 1], [True, True, True])
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from ttr_core.errors import ConfigError

__all__ = ["TensorEnv", "TensorEnvToRslRl", "check_tensor_env"]


@runtime_checkable
class TensorEnv(Protocol):
    """What :class:`TensorEnvToRslRl` needs of an env stepped as tensors (``SAME_STEP`` autoreset).

    :class:`~ttr_tasks.batched_car.BatchedCarEnv` is one; :func:`check_tensor_env` names
    whatever an env lacks, with what it is for (:data:`REQUIREMENTS`).
    """

    num_envs: int
    single_action_space: Any
    max_episode_steps: int
    device: Any
    episode_length: torch.Tensor

    def reset_tensors(self, seed: int | None = None) -> torch.Tensor:
        """Reset every env; the observations ``(N, k)``."""

    def step_tensors(self, actions: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor, dict]:
        """``(obs, reward, terminated, truncated, info)``, each ``(N, ...)``; an env whose episode ended is
        reset in the same step, and ``info["final_obs"]`` holds its observation before the reset."""


#: Each attribute of :class:`TensorEnv` and what rsl-rl or the wrapper uses it for.
REQUIREMENTS: dict[str, str] = {
    "num_envs": "the number of envs (rsl-rl's num_envs)",
    "single_action_space": "one env's action space, a gymnasium Box (rsl-rl's num_actions is its size)",
    "max_episode_steps": "the episode length limit (rsl-rl's max_episode_length)",
    "device": "where the tensors live (rsl-rl's device)",
    "episode_length": "steps into each env's episode, a long tensor (N,) (rsl-rl's episode_length_buf, set by "
                      "OnPolicyRunner(init_at_random_ep_len=True))",
    "reset_tensors": "reset_tensors(seed=None) -> obs (N, k): the first observation",
    "step_tensors": "step_tensors(actions) -> (obs, reward, terminated, truncated, info) with info['final_obs'] "
                    "(the observation before an autoreset)",
}


def check_tensor_env(env: Any) -> None:
    """Check ``env`` against :class:`TensorEnv` before anything is built.

    Raises:
        ConfigError: one error naming every missing attribute and what it is for.
    """
    missing = [name for name in REQUIREMENTS if not hasattr(env, name)]
    missing += [name for name in ("reset_tensors", "step_tensors") if name not in missing
                and not callable(getattr(env, name))]
    if missing:
        lines = "; ".join(f"{name}: {REQUIREMENTS[name]}" for name in missing)
        raise ConfigError(f"TensorEnvToRslRl: {type(env).__name__} lacks {', '.join(missing)} ({lines}). "
                          "See docs/rsl-rl.md, 'Tensor envs'", field="env", value=missing)


class TensorEnvToRslRl(VecEnv):
    """An rsl-rl VecEnv over an env stepped as tensors, with ``SAME_STEP`` autoreset.

    The env is a :class:`TensorEnv` (checked when wrapped: :func:`check_tensor_env`):
    ``num_envs``, ``single_action_space``, ``max_episode_steps``, ``device``,
    ``episode_length`` (a long tensor ``(N,)``), ``reset_tensors(seed=)`` and
    ``step_tensors(actions)``, which returns ``(obs, reward, terminated, truncated, info)``
    with ``info["final_obs"]`` (as :class:`~ttr_tasks.batched_car.BatchedCarEnv`).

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
        check_tensor_env(env)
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
        if "final_obs" not in info:
            raise ConfigError(f"{type(self.env).__name__}.step_tensors gave no info['final_obs']: "
                              f"{REQUIREMENTS['step_tensors']}", field="info.final_obs", value=sorted(info))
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
