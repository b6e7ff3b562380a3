"""A batched simulator as an SB3 VecEnv: :class:`VectorEnvToSB3` over a ``gymnasium.vector.VectorEnv``.

SB3 wants one info dict per env and the last observation of a finished episode in
``infos[i]["terminal_observation"]``; a gymnasium vector env with ``SAME_STEP`` autoreset
(:class:`~ttr_tasks.batched_car.BatchedCarEnv`) gives arrays and ``info["final_obs"]``. The
bridge keeps the arrays too (``vector_info``, ``time_limit``), so
:class:`~ttr_adapters.sb3.VecTTRReward` directly above it reads them whole.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv

from ttr_core.errors import ConfigError


class VectorEnvToSB3(VecEnv):
    """An SB3 VecEnv over a ``gymnasium.vector.VectorEnv`` whose autoreset mode is ``SAME_STEP``.

    Array-valued ``info`` entries become per-env dicts (keys starting with ``_`` and
    ``final_obs`` are dropped); ``terminal_observation`` and ``TimeLimit.truncated`` are
    set as SB3 expects.

    Raises:
        ConfigError: the vector env does not autoreset in the same step.
    """

    def __init__(self, env: Any) -> None:
        mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        if mode != AutoresetMode.SAME_STEP:
            raise ConfigError(
                f"VectorEnvToSB3 needs a vector env with autoreset_mode SAME_STEP (SB3's convention); "
                f"{type(env).__name__} has {mode}. Build it with autoreset_mode=AutoresetMode.SAME_STEP.",
                field="env.metadata.autoreset_mode", value=str(mode),
            )  # fmt: skip
        self.env = env
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
        self._actions: Any = None
        self.vector_info: dict | None = None
        self.time_limit: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
        obs, _ = self.env.reset(seed=seed)
        self._reset_seeds()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
        obs, rewards, terminated, truncated, info = self.env.step(self._actions)
        dones = np.asarray(terminated) | np.asarray(truncated)
        infos: list[dict] = [{} for _ in range(self.num_envs)]
        for key, value in info.items():
            if key.startswith("_") or key == "final_obs":
                continue
            value = np.asarray(value)
            column = value.tolist() if value.ndim == 1 else value  # Python scalars, or one row per env
            for entry, item in zip(infos, column, strict=True):
                entry[key] = item
        final = info.get("final_obs")
        time_limit = np.asarray(truncated) & ~np.asarray(terminated)
        for i in np.flatnonzero(dones):
            infos[i]["terminal_observation"] = final[i]
            infos[i]["TimeLimit.truncated"] = bool(time_limit[i])
        # the same step as arrays, for a wrapper directly around this one that reads whole columns (VecTTRReward)
        self.vector_info, self.time_limit = info, time_limit
        return obs, np.asarray(rewards, dtype=np.float32), dones, infos

    def close(self) -> None:
        self.env.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self.env, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *args: Any, indices: Any = None, **kwargs: Any) -> list[Any]:
        return [getattr(self.env, method_name)(*args, **kwargs)] * len(self._get_indices(indices))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(self._get_indices(indices))

    def get_images(self) -> list[Any]:
        return [None] * self.num_envs


