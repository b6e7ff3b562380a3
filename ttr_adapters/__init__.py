"""Adapters that attach the TTR reward to RL frameworks.

Submodules load lazily, so ``import ttr_adapters`` imports neither gymnasium, torch
nor pybullet:

* :mod:`ttr_adapters.gymnasium`: ``TTRReward`` (single env), ``TTRRewardVector``
  (``gymnasium.vector``), ``make``, ``wrap``, ``wrapper_spec``.
* :mod:`ttr_adapters.batch`: ``TTRRewardFunction``, the reward as a batched function of
  numpy arrays or torch tensors (for tensor-stepped simulators).
* :mod:`ttr_adapters.config`: the env-wrapping config schema.
* :mod:`ttr_adapters.sb3`: ``VecTTRReward`` (any SB3 VecEnv), ``VectorEnvToSB3`` and
  ``TTRLoggerCallback`` (also usable from rl-zoo3 hyperparameter files).
* :mod:`ttr_adapters.rsl_rl`: ``RslRlTTRReward`` (any rsl-rl VecEnv) and ``TensorEnvToRslRl``.
* :mod:`ttr_adapters.pettingzoo`: ``TTRRewardParallel`` and ``ttr_aec``, per-agent rewards.
* :mod:`ttr_tasks.pybullet`: state, collision and lidar helpers for your own robot.

The public API is :data:`__all__` (docs/api.md).
"""

from __future__ import annotations

from ttr_core.lazy import lazy_exports

_LAZY = {
    "TTRReward": "ttr_adapters.gymnasium",
    "TTRRewardVector": "ttr_adapters.gymnasium",
    "make": "ttr_adapters.gymnasium",
    "wrap": "ttr_adapters.gymnasium",
    "wrapper_spec": "ttr_adapters.gymnasium",
    "TTRRewardFunction": "ttr_adapters.batch",
    "EnvTTRConfig": "ttr_adapters.config",
    "load_env_config": "ttr_adapters.config",
    "VecTTRReward": "ttr_adapters.sb3",
    "VectorEnvToSB3": "ttr_adapters.sb3",
    "TTRLoggerCallback": "ttr_adapters.sb3",
    "RslRlTTRReward": "ttr_adapters.rsl_rl",
    "TensorEnvToRslRl": "ttr_adapters.rsl_rl_vecenv",
    "TTRRewardParallel": "ttr_adapters.pettingzoo",
    "ttr_aec": "ttr_adapters.pettingzoo",
    "TTRRewardTransform": "ttr_adapters.torchrl",
    "SkrlTTREnv": "ttr_adapters.skrl",
    "collect_transitions": "ttr_adapters.fit",
    "OutsideGridWarning": "ttr_adapters.grid_watch",
    "UnreachableStartWarning": "ttr_adapters.start_watch",
}

__getattr__, __dir__, __all__ = lazy_exports(__name__, _LAZY)
