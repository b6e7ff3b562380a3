"""The reward-transform interface: TTR values and event flags in, rewards out.

Everything is batched over ``N`` environments. A transform returns the shaped
reward and its parts, so wrappers can log every term and keep the original.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np


@dataclass
class TransitionBatch:
    """One step of ``N`` environments, as a reward transform sees it.

    Attributes:
        states: low-dimensional states s~' after the step, shape ``(N, n)``.
        ttr: TTR values phi(s~'), shape ``(N,)``.
        reached_goal: goal flags, bool ``(N,)``.
        collided: collision flags, bool ``(N,)``.
        env_reward: the environment's original reward, shape ``(N,)``.
        prev_states: s~ before the step ``(N, n)``, or None for transforms that do not need it.
        prev_ttr: phi(s~), shape ``(N,)``, or None.
        valid_prev: False where ``prev_*`` is meaningless (the first step after a reset), ``(N,)``.
        outside: True where s~' was outside the TTR grid, ``(N,)``.
    """

    states: np.ndarray
    ttr: np.ndarray
    reached_goal: np.ndarray
    collided: np.ndarray
    env_reward: np.ndarray
    prev_states: np.ndarray | None = None
    prev_ttr: np.ndarray | None = None
    valid_prev: np.ndarray | None = None
    outside: np.ndarray | None = None
    extras: dict[str, Any] = field(default_factory=dict)


@dataclass(slots=True)
class Transition:
    """One step of one environment, as plain scalars (the single-env fast path; slotted, as one is
    built per step).

    Attributes:
        state: low-dimensional state s~' after the step, shape ``(n,)``.
        ttr: phi(s~').
        reached_goal: goal flag.
        collided: collision flag.
        env_reward: the environment's original reward.
        prev_ttr: phi(s~) before the step, or None on the first step after a reset.
        outside: True where s~' was outside the TTR grid.
        terminated: the env's termination flag.
        prev_state: s~ before the step ``(n,)``, or None on the first step after a reset.
    """

    state: np.ndarray
    ttr: float
    reached_goal: bool
    collided: bool
    env_reward: float
    prev_ttr: float | None = None
    outside: bool = False
    terminated: bool = False
    prev_state: np.ndarray | None = None

    def as_batch(self) -> TransitionBatch:
        """The same step as a batch of one."""
        valid = self.prev_ttr is not None
        return TransitionBatch(
            np.asarray(self.state, dtype=float)[None], np.array([self.ttr]), np.array([self.reached_goal]),
            np.array([self.collided]), np.array([self.env_reward]),
            None if self.prev_state is None else np.asarray(self.prev_state, dtype=float)[None],
            np.array([self.prev_ttr if valid else self.ttr]), np.array([valid]), np.array([self.outside]),
            extras={"terminated": np.array([self.terminated])},
        )  # fmt: skip


@dataclass
class RewardOutput:
    """What a transform returns.

    Attributes:
        reward: shaped reward, shape ``(N,)``.
        parts: named components of the reward, each of shape ``(N,)``, for logging.
    """

    reward: np.ndarray
    parts: dict[str, np.ndarray] = field(default_factory=dict)


class RewardTransform(ABC):
    """Base class of reward transforms (frozen dataclasses holding their parameters).

    Attributes:
        name: registry name, e.g. ``"ttr"``.
        needs_previous: True for transforms (potential-based shaping) that use
            the previous state and TTR value (read by the HER relabeller (``ttr_adapters.relabel``),
            which warns when a relabelled batch has no previous state).
    """

    name: ClassVar[str]
    needs_previous: ClassVar[bool] = False

    @abstractmethod
    def __call__(self, batch: TransitionBatch, gamma: float = 1.0) -> RewardOutput:
        """Compute the reward for a batch of transitions.

        Args:
            batch: the transitions.
            gamma: discount factor (used by potential-based shaping only).
        """

    def single(self, step: Transition, gamma: float = 1.0) -> tuple[float, dict[str, float]]:
        """The reward of one transition and its parts, as floats.

        The default runs a batch of one through :meth:`__call__`; built-in
        transforms override it with scalar arithmetic (the single-env wrapper's
        fast path) and are tested to agree with the batched form.
        """
        out = self(step.as_batch(), gamma)
        return float(out.reward[0]), {name: float(np.asarray(v)[0]) for name, v in out.parts.items()}

    def step_function(self, gamma: float = 1.0, prefix: str = "") -> StepFunction:
        """The reward of one step as one function, ``gamma`` fixed for the run: the single-env wrapper's path.

        ``f(state, prev_state, ttr, prev_ttr, reached_goal, collided, terminated, outside, env_reward)
        -> (reward, parts)`` gives :meth:`single`'s reward for the step that follows a valid one (the
        wrapper has the state before every step, from its reset). The parts are keyed ``prefix +
        name``, ready for ``info``, and always hold ``prefix + "ttr"`` (phi, where the transform has no
        ``ttr`` part of its own).

        The default calls :meth:`single`; built-in transforms return their formula compiled once with
        their numbers as constants (:mod:`ttr_plugins.transforms.step`), and are tested to agree.

        Args:
            gamma: the discount factor of the run.
            prefix: put before each part's name (the wrappers' ``"ttr/"``).
        """
        single, ttr_key = self.single, prefix + "ttr"

        def step(state, prev_state, ttr, prev_ttr, reached_goal, collided, terminated, outside,  # noqa: ANN001, ANN202
                 env_reward):
            reward, parts = single(Transition(state, ttr, reached_goal, collided, env_reward, prev_ttr, outside,
                                              terminated, prev_state), gamma)
            keyed = {prefix + name: value for name, value in parts.items()}
            keyed.setdefault(ttr_key, ttr)
            return reward, keyed

        return step


StepFunction = Callable[..., tuple[float, dict[str, float]]]
"""What :meth:`RewardTransform.step_function` returns: ``f(state, prev_state, ttr, prev_ttr, reached_goal,
collided, terminated, outside, env_reward) -> (reward, parts)``."""
