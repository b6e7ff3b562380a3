"""Episode totals of the reward terms, for loggers: what every wrapper puts in ``info`` at an episode's end.

At the step that ends an episode (terminated or truncated), the wrappers add
``info["ttr_episode"]``: the episode's sums of ``shaped`` (the reward the learner got),
``original`` (the env's own reward) and each part of the transform (``ttr``, ``shaping``,
``progress``, ...). They are computed inside the TTR wrapper, so they are the same whatever
wraps the env outside (``Monitor``, ``RecordEpisodeStatistics``, ``VecNormalize``).
Vector envs follow gymnasium's convention: ``info["ttr_episode"][name]`` is an ``(N,)``
array, valid where the mask ``info["_ttr_episode"]`` is True.
"""

from __future__ import annotations

from typing import Any

import numpy as np

EPISODE_KEY = "ttr_episode"
"""The ``info`` key of the episode totals."""

PART_PREFIX = "ttr/"
"""What comes before a transform part's name in ``info`` (``info["ttr/progress"]``)."""


class EpisodeSums:
    """Running sums of the reward terms of ``num_envs`` envs (floats for one env, ``(N,)`` arrays for more)."""

    def __init__(self, num_envs: int | None = None, part_prefix: str = "") -> None:
        """
        Args:
            num_envs: None for one env (scalars), else the number of envs (arrays ``(N,)``).
            part_prefix: one env: what comes before each recorded part's name (the parts as keyed in
                ``info``); the totals are named without it.
        """
        self.num_envs, self.part_prefix = num_envs, part_prefix
        self.sums: dict[str, Any] = {}
        self._steps: list[tuple[float, float, dict]] = []  # one env: the steps, summed when the episode ends

    def add(self, shaped: Any, original: Any, parts: dict[str, Any]) -> None:
        """Add one step's terms: scalars for one env, ``(N,)`` arrays for a vector.

        One env's steps are kept and summed at the episode's end (:meth:`pop`): an append per
        step instead of a dict update per term. A ``reward_original`` part is the same as
        ``original`` and is not summed twice.
        """
        if self.num_envs is None:
            self._steps.append((shaped, original, parts))  # what recorder() returns does the same
            return
        sums = self.sums
        for name, value in (("shaped", shaped), ("original", original), *parts.items()):
            if name != "reward_original":
                sums[name] = sums.get(name, 0.0) + value

    def recorder(self) -> Any:
        """One env: ``record((shaped, original, parts))``, the same as :meth:`add` without its call
        (the list's own ``append``; it stays valid across episodes)."""
        return self._steps.append

    def pop(self) -> dict[str, float]:
        """The totals of the episode that just ended (one env), and start a new episode."""
        steps = self._steps.copy()
        self._steps.clear()  # the same list: a recorder() stays bound to it
        totals, prefix = {"shaped": 0.0, "original": 0.0}, self.part_prefix
        skip = prefix + "reward_original"
        for shaped, original, parts in steps:  # in step order, as the running sums added them
            totals["shaped"] += shaped
            totals["original"] += original
            for name, value in parts.items():
                if name != skip:
                    totals[name] = totals.get(name, 0.0) + value
        if prefix:
            totals = {name.removeprefix(prefix): value for name, value in totals.items()}
        return {name: float(value) for name, value in totals.items()}

    def pop_done(self, done: np.ndarray) -> dict[str, np.ndarray]:
        """The totals of the envs where ``done`` ``(N,)`` (0 elsewhere), and restart those envs' sums."""
        totals = {}
        for name, value in self.sums.items():
            value = np.broadcast_to(np.asarray(value, dtype=float), done.shape).copy()
            totals[name] = np.where(done, value, 0.0)
            value[done] = 0.0
            self.sums[name] = value
        return totals

    def reset(self) -> None:
        """Forget the running sums (at a full reset)."""
        self.sums = {}
        self._steps.clear()
