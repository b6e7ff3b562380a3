"""The experiment config: tasks x rewards x algorithms x seeds, the budget and the evaluation.

Example (``examples/experiments/smoke.yaml``)::

    name: smoke
    total_steps: 2048
    eval_every: 1024
    eval_episodes: 4
    tasks:
      car: {env: batched_car, ttr_config: examples/car_ttr.yaml, n_envs: 8}
    rewards:
      ttr: {transform: ttr}
      sparse: {transform: sparse}
    algorithms:
      PPO: {kwargs: {n_steps: 64, batch_size: 128}}
    seeds: [0]

Runs are the product of every section unless ``grid`` lists sub-grids (each with its own
``tasks``, ``rewards``, ``algorithms`` and ``seeds``, any left out meaning "all"), so a
screening pass with one seed and a full pass with five fit in one file.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, Field, PositiveInt, model_validator

from ttr_core.config.schema import _Strict, load_config

ALGORITHMS = {
    "PPO": "stable_baselines3:PPO",
    "A2C": "stable_baselines3:A2C",
    "DDPG": "stable_baselines3:DDPG",
    "TD3": "stable_baselines3:TD3",
    "SAC": "stable_baselines3:SAC",
    "TRPO": "sb3_contrib:TRPO",
}
"""Algorithm names understood without a ``class`` field, and where they live."""


class TaskSpec(_Strict):
    """One task: an env, how many copies train in parallel, and its TTR config.

    ``env`` is a registered task (``TTRCar-v0``; a batched one such as ``batched_car``,
    :mod:`ttr_tasks.batched_car`, trains its ``n_envs`` copies in one object) or any gymnasium
    id (``"my_pkg:MyEnv-v0"``); a ``Dict`` observation trains
    with SB3's ``MultiInputPolicy``. ``ttr_config`` is an env-wrapping
    config (state, events, model, grid, goal, obstacles) whose ``env`` section is ignored.

    ``ttr_from_env`` (for envs whose layout is data, such as the car's generated layouts):
    the model, grid, goal, obstacles and solver come from the env's own ``ttr_config(**it)``
    (for example ``{shape: [161, 161, 48], inflate: 0.17}``), and only the state and event
    sections from ``ttr_config``. ``ttr_config`` may also be the config itself, inline (as runs
    shipped to a cluster carry it: :mod:`ttr_experiments.portable`). ``stratum`` labels the task in the results (``open`` or
    ``blocked``); left out, it is the env's ``stratum`` attribute where it has one.
    """

    env: str
    kwargs: dict[str, Any] = {}
    ttr_config: str | dict[str, Any]
    n_envs: PositiveInt = 16
    rescale_actions: bool = True
    success: str = "is_success"
    """How an evaluation episode counts as a success: the ``info`` key the env sets (gymnasium
    robotics: ``success``), or ``terminated`` for envs that end only at their goal (MountainCar)."""
    ttr_from_env: dict[str, Any] | None = None
    stratum: str | None = None


class RewardSpec(_Strict):
    """One reward: a registered transform and its parameters.

    ``scale_to_goal: true`` sets the transform's ``scale`` so that ``scale`` times the mean
    potential (phi, or the distance) over the task's start states equals the transform's
    goal reward (1000): the same rule for every potential, so none is tuned by hand.
    ``scale_goal_reward: true`` multiplies the transform's ``goal_reward`` (1000 unless the
    params give one) by the run's tuned scale factor as well, so that the tuning cannot change
    what the goal pays against the progress: with ``scale_to_goal``, the goal then pays what
    the progress of a mean episode from the start area pays, at every factor.
    ``model`` replaces the ``model`` section of the task's TTR config (the approximate
    model is a choice of the reward, not of the task). ``goal_inset`` shrinks the TTR's goal
    box by that much on each side of each of its axes (``[0.1, 0.1, 0.15]``: 0.1 m in x and y,
    0.15 rad in heading), so that phi is 0 only well inside the env's goal and a learner that
    follows it arrives inside rather than on the edge; the env's own success test is
    untouched (:func:`~ttr_experiments.envs.reward_config`).
    """

    transform: str
    params: dict[str, Any] = {}
    scale_to_goal: bool = False
    scale_goal_reward: bool = False
    model: dict[str, Any] | None = None
    goal_inset: list[Annotated[float, Field(ge=0)]] | None = None

    @model_validator(mode="after")
    def _goal_follows_a_scale(self) -> RewardSpec:
        if self.scale_goal_reward and not (self.scale_to_goal or "scale" in self.params):
            raise ValueError(f"scale_goal_reward: true needs a scale to follow, and the {self.transform!r} reward "
                             "has none: add scale_to_goal: true or a params.scale, or drop scale_goal_reward")
        return self

    def goal_reward(self, factor: float) -> float | None:
        """The run's ``goal_reward`` at the tuned scale ``factor`` (None: the params' own, or none)."""
        if not self.scale_goal_reward:
            return None
        return float(self.params.get("goal_reward", 1000.0)) * factor


class AlgorithmSpec(_Strict):
    """One algorithm: an SB3-style class (by name in :data:`ALGORITHMS` or ``module:Class``)
    and its keyword arguments; ``n_envs`` overrides the task's."""

    cls: str | None = Field(default=None, alias="class")
    kwargs: dict[str, Any] = {}
    n_envs: PositiveInt | None = None


class SubGrid(_Strict):
    """A part of the run grid; a missing list means every entry of that section."""

    tasks: list[str] | None = None
    rewards: list[str] | None = None
    algorithms: list[str] | None = None
    seeds: list[int] | None = None
    total_steps: PositiveInt | None = None


class TuningSpec(_Strict):
    """Fair tuning of every reward's scale on held-out tasks (:mod:`ttr_experiments.tuning`).

    ``tasks`` are tasks of the config that the evaluation grid never trains on; ``factors``
    multiply each tuned reward's scale; ``rewards`` (default: every reward with a scale)
    and ``algorithms`` (default: all) say what is tuned.
    """

    tasks: list[str] = Field(min_length=1)
    factors: list[float] = Field([0.25, 1.0, 4.0], min_length=1)
    rewards: list[str] | None = None
    algorithms: list[str] | None = None
    seeds: list[int] = Field([0], min_length=1)
    total_steps: PositiveInt | None = None

    @model_validator(mode="after")
    def _positive(self) -> TuningSpec:
        for factor in self.factors:
            if not (factor > 0 and factor < float("inf")):
                raise ValueError(f"tuning.factors: {factor!r} must be a positive finite number (it multiplies a "
                                 "reward's scale)")
        return self


class HypothesisSpec(_Strict):
    """A confirmation's hypothesis, as fixed in its config's header: ``P(recipe > against)`` in success AUC
    over the runs both rewards have, in one stratum and for one learner, at least ``at_least`` with the
    95 % interval's lower bound above ``lower_above``. ``ttr experiment plot`` writes its verdict,
    from the unrounded estimate, to ``hypothesis.md`` (:mod:`ttr_experiments.hypothesis`)."""

    against: str
    stratum: str | None = None
    """The stratum the hypothesis is about; None: every task as one."""
    algorithm: str | None = None
    """The learner; None: the config's one algorithm."""
    at_least: float = Field(0.75, ge=0.5, le=1.0)
    """The bar for the estimate (0.5 with ``lower_above: 0.5``: the interval alone decides)."""
    lower_above: float = Field(0.5, ge=0.0, lt=1.0)


class ExperimentConfig(_Strict):
    """The whole experiment; see the module docstring."""

    name: str
    output: str | None = None
    tasks: dict[str, TaskSpec]
    rewards: dict[str, RewardSpec]
    algorithms: dict[str, AlgorithmSpec]
    seeds: list[int] = [0]
    grid: list[SubGrid] | None = None
    total_steps: PositiveInt
    eval_every: PositiveInt
    eval_episodes: PositiveInt = 20
    eval_seed: int = 100_000
    normalize: bool = True
    gamma: float = Field(0.99, gt=0, le=1)
    log_states_every: int = 4
    recipe: str | None = None
    """The reward whose probability of improvement over every other reward ``ttr experiment plot``
    reports (``statistics.md``, :mod:`ttr_experiments.statistics`); None: no statistics."""
    statistics_for: list[str] = []
    """Further rewards whose probability of improvement over every other reward ``plot`` reports, each
    in ``statistics_<reward>.md`` (a candidate is the ``recipe``; the incumbent's view of the same runs here)."""
    pooled_statistics: str | None = None
    """A label for every task as one stratum (``"all 12 layouts"``): ``ttr experiment plot`` then also
    writes ``statistics_pooled.md``, the statistics over the strata pooled (a confirmation's measure
    where its hypothesis is about all its tasks); None: per stratum only."""
    tuning: TuningSpec | None = None
    """Tune each reward's scale on held-out tasks first, with the same budget for every reward."""
    hypothesis: HypothesisSpec | None = None
    """A confirmation's hypothesis about the ``recipe`` (:class:`HypothesisSpec`); ``plot`` writes its verdict."""
    pages: list[str] = []
    """Markdown pages whose generated blocks (:mod:`ttr_experiments.pages`) ``ttr experiment plot``
    refreshes after writing ``summary.md``, relative to the folder it runs from."""

    @model_validator(mode="after")
    def _known_names(self) -> ExperimentConfig:
        sections = {"tasks": self.tasks, "rewards": self.rewards, "algorithms": self.algorithms}
        _check_name("name", self.name)
        for section, table in sections.items():
            for name in table:
                _check_name(f"{section}.{name}", name)
        for i, sub in enumerate(self.grid or []):
            for section, table in sections.items():
                for name in getattr(sub, section) or []:
                    if name not in table:
                        raise ValueError(f"grid[{i}].{section} names {name!r}, which is not in {section} "
                                         f"(known: {sorted(table)})")
        for name, task in self.tasks.items():
            if isinstance(task.ttr_config, str) and not Path(task.ttr_config).is_file():
                raise ValueError(f"tasks.{name}.ttr_config: no file {task.ttr_config!r} (paths are relative to the "
                                 "folder you run `ttr experiment` from)")
        if self.tuning is not None:
            tuning = self.tuning
            for section, names in (("tasks", tuning.tasks), ("rewards", tuning.rewards or []),
                                   ("algorithms", tuning.algorithms or [])):
                for name in names:
                    if name not in sections[section]:
                        raise ValueError(f"tuning.{section} names {name!r}, which is not in {section} "
                                         f"(known: {sorted(sections[section])})")
            for i, sub in enumerate(self.grid or []):
                for name in set(sub.tasks or []) & set(tuning.tasks):
                    raise ValueError(f"grid[{i}].tasks names {name!r}, a tuning task: the evaluation grid must not "
                                     "train on the tasks its scales were tuned on (drop it from one list)")
        if self.recipe is not None and self.recipe not in self.rewards:
            raise ValueError(f"recipe: {self.recipe!r} is not in rewards (known: {sorted(self.rewards)})")
        for name in self.statistics_for:
            if name not in self.rewards:
                raise ValueError(f"statistics_for names {name!r}, which is not in rewards (known: {sorted(self.rewards)})")
        if (self.statistics_for or self.pooled_statistics) and self.recipe is None:
            raise ValueError("statistics_for and pooled_statistics add to the recipe's statistics: name a recipe")
        if self.hypothesis is not None:
            hypothesis = self.hypothesis
            if self.recipe is None:
                raise ValueError("hypothesis: it is about the recipe; name a recipe")
            if hypothesis.against not in self.rewards or hypothesis.against == self.recipe:
                raise ValueError(f"hypothesis.against: {hypothesis.against!r} is not another reward of rewards "
                                 f"(known: {sorted(set(self.rewards) - {self.recipe})})")
            if hypothesis.algorithm is None and len(self.algorithms) > 1:
                raise ValueError(f"hypothesis.algorithm: the config has {len(self.algorithms)} algorithms "
                                 f"({sorted(self.algorithms)}); name the one the hypothesis is about")
            if hypothesis.algorithm is not None and hypothesis.algorithm not in self.algorithms:
                raise ValueError(f"hypothesis.algorithm: {hypothesis.algorithm!r} is not in algorithms "
                                 f"(known: {sorted(self.algorithms)})")
        for page in self.pages:
            if not Path(page).is_file():
                raise ValueError(f"pages: no file {page!r} (paths are relative to the folder you run `ttr experiment` "
                                 "from)")
        for name, algo in self.algorithms.items():
            if algo.cls is None and name not in ALGORITHMS:
                raise ValueError(f"algorithms.{name}: unknown algorithm name; give 'class: module:Class' "
                                 f"or use one of {sorted(ALGORITHMS)}")
        return self


NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
"""What an experiment, task, reward or algorithm name may be: it becomes part of a file name."""


def _check_name(field: str, name: str) -> None:
    """Refuse a name that would leave the output folder or break a run id (``__`` joins its parts)."""
    if not NAME.match(name) or "__" in name or len(name) > 100:
        raise ValueError(f"{field}: the name {name[:100]!r} becomes part of a file name; use letters, digits and "
                         "_ . + - (not starting with . or a separator, no '__', at most 100 characters)")


@dataclass(frozen=True)
class RunSpec:
    """One training run of the grid."""

    task: str
    reward: str
    algorithm: str
    seed: int
    total_steps: int
    scale_factor: float = 1.0
    """Multiplies the reward's scale (chosen by the tuning, :mod:`ttr_experiments.tuning`)."""
    tuning: bool = False
    """A tuning run: stored under ``tuning/``, its reward column ``name@factor``."""

    @property
    def label(self) -> str:
        """The reward column of the run's rows: the reward, or ``reward@factor`` for a tuning run."""
        return f"{self.reward}@{self.scale_factor:g}" if self.tuning else self.reward

    @property
    def run_id(self) -> str:
        """A file-name-safe id, ``task__reward__algorithm__s<seed>`` (``__x<factor>`` for a tuning run)."""
        base = f"{self.task}__{self.reward}__{self.algorithm}__s{self.seed}"
        return f"{base}__x{self.scale_factor:g}" if self.tuning else base


def load_experiment(source: str | os.PathLike | dict | BaseModel) -> ExperimentConfig:
    """Validate an experiment config (YAML path, dict or model).

    Raises:
        ConfigError: naming the field path and the bad value.
    """
    return load_config(source, ExperimentConfig)


def output_dir(config: ExperimentConfig) -> Path:
    """Where the experiment writes: ``output``, or ``results/<name>``."""
    return Path(config.output or Path("results") / config.name)


def run_specs(config: ExperimentConfig) -> list[RunSpec]:
    """Every run of the grid, without duplicates, in the order of the sub-grids (each one
    seed-major), so the config decides what a partial experiment has first. Tuning tasks
    are left out of a sub-grid that lists no tasks."""
    subgrids = config.grid or [SubGrid()]
    held_out = set(config.tuning.tasks) if config.tuning is not None else set()
    runs: dict[str, RunSpec] = {}
    for sub in subgrids:
        for seed in sub.seeds or config.seeds:
            for task in sub.tasks or [t for t in config.tasks if t not in held_out]:
                for algorithm in sub.algorithms or list(config.algorithms):
                    for reward in sub.rewards or list(config.rewards):
                        spec = RunSpec(task, reward, algorithm, seed, sub.total_steps or config.total_steps)
                        runs.setdefault(spec.run_id, spec)
    return list(runs.values())
