"""Success rate on held-out seeded episodes, with the learner's deterministic policy."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecNormalize


@dataclass(frozen=True)
class Evaluation:
    """Outcome of ``episodes`` evaluation episodes.

    Attributes:
        success_rate: fraction that reached the goal (``info["is_success"]``).
        collision_rate: fraction that ended in a collision (``info["collision"]``).
        mean_length: mean episode length in steps.
        mean_return: mean undiscounted return of the env's own (sparse) reward.
    """

    success_rate: float
    collision_rate: float
    mean_length: float
    mean_return: float


def evaluate(model: Any, venv: VecEnv, seed: int, normalizer: VecNormalize | None = None,
             success_key: str = "is_success") -> Evaluation:
    """Run the first episode of every env of ``venv`` (seeded with ``seed``) to its end.

    Args:
        model: an SB3 model (``predict(obs, deterministic=True)``).
        venv: evaluation envs without reward wrapper or normalization; one episode each.
        seed: the evaluation seed (the same at every evaluation, so the episodes are the same).
        normalizer: the training ``VecNormalize`` whose observation statistics the policy expects.
        success_key: the ``info`` key of a success, or ``"terminated"``: an episode end that is no time-out.
    """
    n = venv.num_envs
    venv.seed(seed)
    obs = venv.reset()
    finished = np.zeros(n, dtype=bool)
    success, collision = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    length, returns = np.zeros(n), np.zeros(n)
    while not finished.all():
        policy_obs = normalizer.normalize_obs(obs) if normalizer is not None else obs
        actions, _ = model.predict(policy_obs, deterministic=True)
        obs, rewards, dones, infos = venv.step(actions)
        active = ~finished
        length[active] += 1
        returns[active] += rewards[active]
        for i in np.flatnonzero(dones & active):
            if success_key == "terminated":
                success[i] = not infos[i].get("TimeLimit.truncated", False)
            else:
                success[i] = bool(infos[i].get(success_key, False))
            collision[i] = bool(infos[i].get("collision", False))
        finished |= dones
    return Evaluation(float(success.mean()), float(collision.mean()), float(length.mean()), float(returns.mean()))
