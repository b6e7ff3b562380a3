"""The TTR reward as a plain batched function: numpy arrays in, or torch tensors on any device.

For simulators that step thousands of environments as tensors (GPU physics,
rsl-rl style ``VecEnv`` code) there is no gymnasium wrapper to hang the reward on;
call :class:`TTRRewardFunction` inside the env's own reward computation instead.
The gymnasium wrappers use the same object.

Example:
    >>> import numpy as np
    >>> reward_fn = TTRRewardFunction("examples/point_ttr.yaml")
    >>> out = reward_fn(np.array([[0.0, 0.0], [0.6, 0.6]]), env_reward=np.zeros(2), terminated=np.zeros(2, bool))
    >>> out.reward[1], bool(out.reward[0] == -out.parts["ttr"][0])
    (np.float64(1000.0), True)
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from ttr_adapters.config import EnvTTRConfig, load_env_config
from ttr_adapters.goal_target import resolve_goal_target
from ttr_adapters.goals import PerGoalRegion, PerGoalTTR, check_goal_frame
from ttr_adapters.grid_watch import GridWatch
from ttr_adapters.nan_policy import NaNPolicy
from ttr_adapters.start_watch import StartWatch
from ttr_core.artifact.cache import TTRCache
from ttr_core.artifact.load import load_ttr
from ttr_core.config.instantiate import instantiate
from ttr_core.errors import ConfigError
from ttr_core.hashing import canonical_json
from ttr_core.pipeline import TTRProblem
from ttr_core.plugins.registry import get_registry
from ttr_core.runtime.arrays import is_tensor, namespace
from ttr_core.runtime.transform import RewardOutput, RewardTransform, TransitionBatch


def load_reference(reference: str | os.PathLike) -> Any:
    """Load a TTR artifact from an ``.npz`` path or a cache key.

    Raises:
        ConfigError: naming the reference when it is neither an existing file nor a cached key.
    """
    path = Path(reference)
    if path.suffix == ".npz" or path.exists():
        if not path.exists():
            raise ConfigError(f"ttr: no TTR file at {str(path)!r}; save one with `ttr solve CONFIG -o FILE.npz`",
                              field="ttr", value=str(reference))
        return load_ttr(path)
    found = TTRCache().get(str(reference)) if TTRCache.is_key(str(reference)) else None
    if found is None:
        raise ConfigError(
            f"ttr: {str(reference)!r} is neither a .npz file nor a key in the TTR cache ({TTRCache().directory}); "
            "`ttr cache list` shows the keys", field="ttr", value=str(reference),
        )  # fmt: skip
    return found


def check_pinned(ttr: Any, problem: TTRProblem) -> None:
    """Check a pinned TTR against the config's problem: state dimension, grid, model, goal, obstacles.

    Only what the artifact records is compared (a hand-built ``TTRFunction`` has a grid but no model).

    Raises:
        ConfigError: field ``ttr``, naming each part that differs, with both values.
    """
    expected = {
        "grid": problem.grid.to_dict(),
        "model": {"class": problem.description()["model_class"], "params": problem.model.params()},
        "goal": problem.goal.to_dict(),
        "obstacles": problem.obstacles.to_dict() if problem.obstacles is not None else None,
    }
    metadata = getattr(ttr, "metadata", {}) or {}
    differ = []
    if getattr(ttr, "state_dim", problem.model.state_dim) != problem.model.state_dim:
        differ.append(f"state dimension: the TTR has {ttr.state_dim}, the config's model {problem.model.state_dim}")
    for part, value in expected.items():
        if part in metadata and canonical_json(metadata[part]) != canonical_json(value):
            differ.append(f"{part}: the TTR has {_short(metadata[part])}, the config {_short(value)}")
    if differ:
        raise ConfigError("ttr: the pinned TTR was not solved for this config's problem; " + "; ".join(differ)
                          + ". Solve the config again (`ttr solve CONFIG -o FILE.npz`) or pin the matching TTR",
                          field="ttr", value=metadata.get("content_hash"))


def _short(value: Any, limit: int = 160) -> str:
    text = canonical_json(value)
    return text if len(text) <= limit else text[:limit] + "..."


class TTRRewardFunction:
    """Batched reward of a TTR config: states ``(N, n)`` in, rewards ``(N,)`` out.

    Args:
        config: YAML path, dict or validated config (``env`` and ``state`` sections optional).
        ttr: the TTR function to use instead of solving or loading the config's: an
            artifact object, a path to a saved ``.npz`` artifact (``ttr solve -o``), or a
            cache key (the file name in ``ttr cache list``). Paths and keys are serialisable.
        transform: a transform instance instead of the config's ``transform`` section.

    With ``goal_conditioned: {mode: per_goal}`` the states carry their goals, ``(N, n + k)``
    (what :class:`~ttr_adapters.extract.StateExtractor` returns), and each goal gets its own
    TTR (:class:`~ttr_adapters.goals.PerGoalTTR`); ``goal_frame`` states are relative to the goal.

    Attributes:
        problem: the :class:`~ttr_core.pipeline.TTRProblem` of the config.
        ttr: the TTR function (solved on first use, then loaded from the cache).
        goal_set: the goal set, or per goal the goal set of each row's goal.
        transform: the reward transform.
        gamma: discount factor passed to the transform.
    """

    def __init__(
        self,
        config: str | os.PathLike | dict | BaseModel,
        *,
        ttr: Any = None,
        transform: RewardTransform | None = None,
    ) -> None:
        self.config: EnvTTRConfig = load_env_config(config)
        self.problem = TTRProblem.from_config(self.config)
        self.goal_set = self.problem.goal
        conditioning = self.config.goal_conditioned
        if conditioning is not None and conditioning.mode == "goal_frame":
            check_goal_frame(self.problem, conditioning)
        if conditioning is not None and conditioning.mode == "per_goal":
            if ttr is not None:
                raise ConfigError("ttr: a pinned TTR serves one goal; goal_conditioned.mode: per_goal solves one per "
                                  "goal (drop ttr=, or use mode: goal_frame)", field="ttr", value=str(ttr)[:80])
            ttr = PerGoalTTR(self.config, conditioning)
            self.goal_set = PerGoalRegion(ttr)
        elif ttr is None:
            ttr = self.problem.solve_cached()[0]
        else:
            if isinstance(ttr, (str, os.PathLike)):
                ttr = load_reference(ttr)
            check_pinned(ttr, self.problem)
        self.ttr = ttr
        if transform is None:
            spec = self.config.transform
            params = resolve_goal_target(spec.params, self.problem.goal, self.problem.grid, conditioning is not None)
            transform = instantiate(get_registry().transform(spec.name), params, "transform.params",
                                    f"transform {spec.name!r}")
        self.transform = transform
        self.gamma = self.config.gamma
        state = self.config.state
        self.nan_policy = NaNPolicy(state.nan, f"state (source {state.source!r})", getattr(ttr, "cap", 0.0))
        self.grid_watch = GridWatch(self.problem.grid, self.problem.model.state_names)
        self.start_watch = StartWatch.for_ttr(ttr, self.problem.model.state_names)

    def in_set(self, which: str, states: Any) -> Any:
        """Membership of ``states`` ``(N, n)`` in the config's ``"goal"`` or ``"obstacles"`` set, bool ``(N,)``.

        Tensors are tested on the CPU and the flags returned on their device.
        """
        target = self.goal_set if which == "goal" else self.problem.obstacles
        xp = namespace(states)
        if target is None:
            return xp.asarray(np.zeros(len(states), dtype=bool), xp.bool)
        host = states.detach().cpu().numpy() if is_tensor(states) else np.asarray(states, dtype=float)
        if which == "obstacles":  # per goal, the goal's columns follow the state's
            host = host[:, : self.problem.model.state_dim]
        grid = self.problem.grid
        return xp.asarray(target.contains(grid.wrap(host), grid), xp.bool)

    def __call__(
        self,
        states: Any,
        *,
        env_reward: Any,
        terminated: Any,
        reached_goal: Any = None,
        collided: Any = None,
        prev_states: Any = None,
        prev_ttr: Any = None,
        valid_prev: Any = None,
    ) -> RewardOutput:
        """Rewards of ``N`` transitions ending in ``states``.

        Args:
            states: low-dimensional states after the step, ``(N, n)`` (numpy or torch).
            env_reward: the environment's reward, ``(N,)``.
            terminated: episode-termination flags, ``(N,)``.
            reached_goal: goal flags ``(N,)``; None tests the config's goal set.
            collided: collision flags ``(N,)``; None tests the config's obstacles (none: all False).
            prev_states, prev_ttr, valid_prev: the previous states, their phi and validity,
                for transforms with ``needs_previous`` (potential-based shaping).

        Returns:
            The reward ``(N,)`` and its parts; ``parts["ttr"]`` is phi of ``states``.
        """
        xp = namespace(states)
        phi, outside = self.ttr.evaluate(states)
        self.grid_watch.check(states, outside)
        states, phi, nan_counts = self.nan_policy.batch(states, phi, prev_states, prev_ttr, valid_prev)
        collided = self.in_set("obstacles", states) if collided is None else xp.asarray(collided, xp.bool)
        if reached_goal is None:
            reached_goal = self.in_set("goal", states)
        reached_goal = xp.where(collided, False, xp.asarray(reached_goal, xp.bool))
        batch = TransitionBatch(
            states, phi, reached_goal, collided, xp.asarray(env_reward, phi.dtype), prev_states, prev_ttr, valid_prev,
            outside, extras={"terminated": xp.asarray(terminated, xp.bool)},
        )  # fmt: skip
        out = self.transform(batch, self.gamma)
        out.parts.setdefault("ttr", phi)
        if self.nan_policy.mode == "warn":  # counted per env (ttr_adapters.nan_policy)
            out.parts["nan_states"] = phi.new_tensor(nan_counts) if is_tensor(phi) else nan_counts.copy()
        return out
