"""One run of the grid: build the envs, train the learner, evaluate every ``eval_every`` steps.

Each evaluation appends a row to the run's CSV as it happens (see :mod:`ttr_experiments.store`);
the states visited in training are logged for the heatmap figures.
"""

from __future__ import annotations

import importlib
import os
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from ttr_experiments.config import ALGORITHMS, ExperimentConfig, RewardSpec, RunSpec
from ttr_experiments.records import run_settings
from ttr_experiments.store import RunWriter

OFF_POLICY = ("DDPG", "TD3", "SAC")


def algorithm_class(name: str, cls: str | None) -> type:
    """The learner class of an algorithm entry."""
    module, _, attr = (cls or ALGORITHMS[name]).partition(":")
    return getattr(importlib.import_module(module), attr)


def _policy_kwargs(name: str, kwargs: dict, action_dim: int) -> dict:
    kwargs = dict(kwargs)
    noise = kwargs.pop("action_noise_std", None)
    if noise is not None:
        from stable_baselines3.common.noise import NormalActionNoise

        kwargs["action_noise"] = NormalActionNoise(np.zeros(action_dim), noise * np.ones(action_dim))
    return kwargs


class EvalAndLog(BaseCallback):
    """Evaluates every ``every`` steps and records the visited low-dimensional states.

    Attributes:
        states: blocks of rows ``(step, s~...)``, float32, one block every ``log_every`` calls.
    """

    def __init__(self, evaluate: Callable[[int], None], every: int, state_indices: list[int], log_every: int,
                 state_key: str | None = None) -> None:
        super().__init__()
        self.state_key = state_key
        self.evaluate_now, self.every, self.next_eval = evaluate, every, every
        self.state_indices, self.log_every = state_indices, log_every
        self.states: list[np.ndarray] = []
        self._calls = 0

    def _on_step(self) -> bool:
        self._calls += 1
        if self.log_every and self._calls % self.log_every == 0:
            env = self.training_env
            obs = env.get_original_obs() if hasattr(env, "get_original_obs") else self.locals["new_obs"]
            if isinstance(obs, dict):  # a Dict observation: the state's key
                obs = obs[self.state_key]
            rows = np.asarray(obs)[:, self.state_indices]
            self.states.append(np.column_stack([np.full(len(rows), self.num_timesteps), rows]).astype(np.float32))
        if self.num_timesteps >= self.next_eval:
            self.evaluate_now(self.num_timesteps)
            self.next_eval += self.every
        return True


def run_reward(config: ExperimentConfig, spec: RunSpec, ttr: Any = None) -> tuple[RewardSpec, float | None]:
    """The reward one run trains with, and its transform's ``scale`` (None: the params' own).

    ``scale_to_goal`` sets the scale to the goal reward over the mean potential of the task's
    start states; the run's tuned factor (:mod:`ttr_experiments.tuning`) multiplies it, and,
    with ``scale_goal_reward``, the goal reward too.
    """
    from ttr_experiments.envs import start_potential

    task, reward = config.tasks[spec.task], config.rewards[spec.reward]
    scale = None
    if reward.scale_to_goal:
        goal_reward = float(reward.params.get("goal_reward", 1000.0))
        scale = goal_reward / start_potential(task, reward, config.gamma, ttr=ttr)
    elif spec.scale_factor != 1.0:
        scale = float(reward.params.get("scale", 1.0))
    if scale is not None:
        scale *= spec.scale_factor
    tuned_goal = reward.goal_reward(spec.scale_factor)
    if tuned_goal is not None:  # scale_goal_reward: the goal pays in proportion to the progress at every factor
        reward = reward.model_copy(update={"params": {**reward.params, "goal_reward": tuned_goal}})
    return reward, scale


def train_run(config: ExperimentConfig, spec: RunSpec, out_dir: Path, ttr: Any = None) -> Path:
    """Train one run and write its CSV rows, visited states and a done marker.

    ``ttr``: the run's TTR, solved elsewhere (a cluster's driver shares it); None solves it or
    loads it from the cache.

    Returns:
        The run's CSV path.
    """
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # one state at a time never pays for threads
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    from ttr_experiments.envs import base_vec_env, task_stratum, training_vec_env

    torch.set_num_threads(1)
    if torch.get_num_interop_threads() > 1:
        try:
            torch.set_num_interop_threads(1)
        except RuntimeError:  # already started in this process
            pass
    task, algo = config.tasks[spec.task], config.algorithms[spec.algorithm]
    n_envs = algo.n_envs or task.n_envs
    reward, scale = run_reward(config, spec, ttr)
    venv = training_vec_env(task, reward, n_envs, spec.seed, config.gamma, scale, ttr=ttr)
    venv_config = venv.config
    state_indices = list(venv_config.state.indices or range(venv.reward_fn.problem.model.state_dim))
    normalizer = None
    if config.normalize:
        venv = normalizer = VecNormalize(venv, gamma=config.gamma)
    eval_env = base_vec_env(task, config.eval_episodes)
    from ttr_experiments.evaluation import evaluate

    writer = RunWriter(out_dir, spec, extra={"scale": scale if scale is not None else reward.params.get("scale", ""),
                                             "stratum": task_stratum(task)}, settings=run_settings(config, spec))
    started = time.perf_counter()

    def evaluate_at(step: int) -> None:
        result = evaluate(model, eval_env, config.eval_seed, normalizer, task.success)
        elapsed = time.perf_counter() - started
        writer.row(step, result, elapsed)
        print(f"  {spec.run_id}: step {step:,}/{spec.total_steps:,}, success {result.success_rate:.2f}, "
              f"collisions {result.collision_rate:.2f} ({elapsed:.0f} s)", file=sys.stderr, flush=True)

    cls = algorithm_class(spec.algorithm, algo.cls)
    kwargs = _policy_kwargs(spec.algorithm, algo.kwargs, venv.action_space.shape[0])
    policy = "MultiInputPolicy" if isinstance(venv.observation_space, gym.spaces.Dict) else "MlpPolicy"
    model = cls(policy, venv, gamma=config.gamma, seed=spec.seed, device="cpu", verbose=0, **kwargs)
    callback = EvalAndLog(evaluate_at, config.eval_every, state_indices, config.log_states_every, venv_config.state.key)
    evaluate_at(0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model.learn(spec.total_steps, callback=callback)
    if writer.last_step < model.num_timesteps:
        evaluate_at(model.num_timesteps)
    states = np.concatenate(callback.states) if callback.states else np.zeros((0, 1 + len(state_indices)), np.float32)
    writer.finish(states)
    venv.close()
    eval_env.close()
    return writer.path
