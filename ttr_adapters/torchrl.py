"""TorchRL adapter: the TTR reward as a TorchRL ``Transform`` on any TensorDict env.

``TransformedEnv(env, TTRRewardTransform(config))`` replaces the ``reward`` of every step with
the TTR reward of the config, computed by :class:`~ttr_adapters.batch.TTRRewardFunction`
(numpy on the CPU, torch on other devices) from the step's TensorDict:

* the state after the step from ``("next", obs_key)`` (TorchRL keeps the real last
  observation there; the reset comes after), the state before it from ``obs_key``, both
  read by the config's ``state.indices`` / ``state.slice``;
* goal and collision flags from the TTR's sets (``ttr_goal``, ``obstacles``), termination
  (``terminated``: ``("next", "terminated")``), nowhere (``none``), or a TensorDict entry
  (``source: info, key: K`` reads ``("next", K)``; a gym env's info reaches the TensorDict through
  ``env.set_info_dict_reader``);
* the env's own reward is the transform's ``r_env``; with ``keep_original`` it stays in the
  TensorDict as ``("next", "reward_original")``, a second reward entry of the same spec;
* a reset whose start states read the TTR's cap (unreachable) warns once, as the other wrappers
  do (:class:`~ttr_adapters.start_watch.UnreachableStartWarning`).

The batch shape of the env (one env, or a batched/parallel env) is kept. ``check_env_specs``
passes on the transformed env (``tests/adapters/test_torchrl.py``).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import torch
from pydantic import BaseModel
from torchrl.envs import Transform

from ttr_adapters.batch import TTRRewardFunction
from ttr_adapters.events import EventDetector
from ttr_adapters.extract import state_columns
from ttr_core.errors import ConfigError
from ttr_core.runtime.transform import RewardTransform

__all__ = ["TTRRewardTransform"]

_FLAG_SOURCES = ("ttr_goal", "obstacles", "terminated", "none", "info")


class TTRRewardTransform(Transform):
    """Replace the env's ``reward`` with the TTR reward of ``config``.

    Args:
        config: an env-wrapping config (its ``env`` section is ignored).
        obs_key: the observation entry the state is read from.
        ttr: a pinned TTR, as for ``TTRRewardFunction``.
        transform: a transform instance, as for ``TTRRewardFunction``.
        keep_original: also write the env's reward as ``("next", "reward_original")``.

    Raises:
        ConfigError: the state or a flag cannot be read from a TensorDict (a source other than
            ``obs`` for the state; ``attr`` or ``callable`` flags).
    """

    def __init__(self, config: str | os.PathLike | dict | BaseModel, *, obs_key: str = "observation",
                 ttr: Any = None, transform: RewardTransform | None = None, keep_original: bool = True) -> None:
        super().__init__(in_keys=[obs_key, "reward"], out_keys=["reward"])
        self.reward_fn = TTRRewardFunction(config, ttr=ttr, transform=transform)
        self.config = self.reward_fn.config
        state = self.config.state
        if state.source != "obs":
            raise ConfigError(f"state.source={state.source!r}: TTRRewardTransform reads the state from the "
                              f"observation entry {obs_key!r} (state: {{source: obs, indices: [...]}})",
                              field="state.source", value=state.source)
        for which in ("goal_detection", "collision_detection"):
            source = getattr(self.config, which).source
            if source not in _FLAG_SOURCES:
                raise ConfigError(f"{which}.source={source!r} cannot be read from a TensorDict; use one of "
                                  f"{_FLAG_SOURCES}", field=f"{which}.source", value=source)
        self.obs_key, self.keep_original = obs_key, keep_original
        self._columns = state_columns(state)
        problem = self.reward_fn.problem
        self.detectors = {which: EventDetector(getattr(self.config, which), region, problem.grid, which)
                          for which, region in (("goal_detection", self.reward_fn.goal_set),
                                                ("collision_detection", problem.obstacles))}

    def _state(self, observation: torch.Tensor) -> torch.Tensor:
        flat = observation.reshape(-1, observation.shape[-1])
        return flat if self._columns is None else flat[:, self._columns]

    def _flag(self, which: str, next_tensordict: Any, states: np.ndarray, terminated: torch.Tensor) -> Any:
        detector = self.detectors[which]
        if detector.tests_own_set:
            return None  # the reward function tests its own set
        try:
            flags = detector.from_tensors(next_tensordict, torch.from_numpy(states), terminated)
        except ConfigError as exc:  # an entry the step does not have: say how a gym env's info gets there
            raise ConfigError(f"{exc}; a gym env's info keys reach the step's TensorDict through "
                              "env.set_info_dict_reader()", field=exc.field, value=exc.value) from None
        return flags.cpu().numpy()

    def _terminated(self, next_tensordict: Any, n: int) -> torch.Tensor:
        """The step's ``terminated`` entry ``(n,)`` on the CPU; all False where there is none, unless an
        event is read from it."""
        if "terminated" in next_tensordict.keys():
            return next_tensordict["terminated"].reshape(n).bool().cpu()
        for which, detector in self.detectors.items():
            if detector.kernel_mode == "terminated":
                raise ConfigError(f"{which}: the step's TensorDict has no entry 'terminated' (keys: "
                                  f"{sorted(map(str, next_tensordict.keys()))})", field=f"{which}.source",
                                  value="terminated")
        return torch.zeros(n, dtype=torch.bool)

    def _step(self, tensordict: Any, next_tensordict: Any) -> Any:
        reward = next_tensordict["reward"]
        states = self._state(next_tensordict[self.obs_key]).detach().double().cpu().numpy()
        prev = self._state(tensordict[self.obs_key]).detach().double().cpu().numpy()
        n = len(states)
        terminated = self._terminated(next_tensordict, n)
        collided = self._flag("collision_detection", next_tensordict, states, terminated)
        goal = self._flag("goal_detection", next_tensordict, states, terminated)
        prev_phi = self.reward_fn.ttr.evaluate(prev)[0]
        out = self.reward_fn(states, env_reward=reward.reshape(n).detach().double().cpu().numpy(),
                             terminated=terminated.numpy(), reached_goal=goal, collided=collided, prev_states=prev,
                             prev_ttr=prev_phi, valid_prev=np.ones(n, dtype=bool))  # fmt: skip
        if self.keep_original:
            next_tensordict.set("reward_original", reward.clone())
        shaped = torch.as_tensor(np.asarray(out.reward), dtype=reward.dtype, device=reward.device)
        next_tensordict.set("reward", shaped.reshape(reward.shape))
        return next_tensordict

    def _call(self, next_tensordict: Any) -> Any:  # the reward needs the step's start too: see _step
        return next_tensordict

    def _reset(self, tensordict: Any, tensordict_reset: Any) -> Any:
        """The reset passes through; its start states go to the reward's
        :class:`~ttr_adapters.start_watch.StartWatch` until it has warned (only the envs that reset, where
        the env says which by ``"_reset"``)."""
        watch = self.reward_fn.start_watch
        if watch.warned or self.obs_key not in tensordict_reset.keys():
            return tensordict_reset
        states = self._state(tensordict_reset[self.obs_key]).detach().double().cpu().numpy()
        which = tensordict.get("_reset", None) if tensordict is not None else None
        if which is not None and which.numel() == len(states):
            states = states[which.reshape(-1).cpu().numpy()]
        if len(states):
            watch.check(states, self.reward_fn.ttr.evaluate(states)[0])
        return tensordict_reset

    def transform_reward_spec(self, reward_spec: Any) -> Any:
        """The full reward spec, with ``reward_original`` beside ``reward`` (same shape and dtype) when kept."""
        if self.keep_original and "reward" in reward_spec.keys():
            reward_spec["reward_original"] = reward_spec["reward"].clone()
        return reward_spec
