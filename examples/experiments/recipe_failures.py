"""Why the recipe's failed benchmark runs fail, and a pilot of the TTR model that might fix it.

Two steps, each storing what docs/results.md quotes ("Why the recipe's learners time out"):

``diagnose`` trains again, from the same specs and seeds, every PPO run of the recipe in
``results/benchmark`` that ended timing out (final success below one half and collisions at
most 0.05), keeping the states visited in training. It checks that each rerun's evaluations
equal the stored run's (training is deterministic on the CPU), then writes
``results/recipe_failures/diagnosis.md`` (and the states it reads, ``near_goal.npz``): where each learner spent the last third of its
training, how much of it within 1 m of the goal and inside the goal's position box, and which
headings it had there (the goal region ``S_g`` is a box in ``(x, y, theta)``: the position
box [3.7, 4.3]^2 and headings in [0.45, 1.05] rad). A state in the box with its heading in
the window ends the episode in success, and the step that ends an episode records the reset
state, so every recorded state in the box has a heading outside the window: the table says
on which side.

``pilot``, exploratory, on the benchmark's four tuning layouts only (never on an evaluated
one): the recipe against the same reward with a TTR model that cannot turn in place,
``min_speed`` 0.5 and the Dubins car (``min_speed = max_speed``), which would steer the
learner into the goal with its heading, each at the recipe's tuned x25; and the recipe's own
scale with a goal reward that grows with it (25,000 instead of 1,000, at x1: the same
progress per step), which pays the last turn into the goal 25 times more. 3 seeds, 150k steps.
Results: ``results/recipe_failures/results.csv`` and ``summary.md``.

``diagnose-sac`` reads the same for the recipe's SAC runs that ended timing out, from the states
the benchmark itself kept in training (``results/benchmark/states``, not in git: only the runs
trained where the table is made have them), with no rerun: ``diagnosis_sac.md`` and
``near_goal_sac.npz`` (the states within 2 m of the goal, since a SAC learner that fails may
stop further out), and for each the ``distance_progress`` run of the same layout and seed.

    python examples/experiments/recipe_failures.py diagnose      # ~10 runs, minutes on 2 cores
    python examples/experiments/recipe_failures.py pilot         # 48 runs, about 15 minutes
    python examples/experiments/recipe_failures.py diagnose-sac  # seconds: stored states only

``inset-headings`` asks the same of ``examples/experiments/goal_inset.yaml``'s runs, from their own
training states (``results/goal_inset/states``, not in git): did the candidate's TTR goal inset
change the headings with which its learners cross the goal's position box without finishing?
``results/goal_inset/arrival_headings.md`` and ``in_box.npz`` (per run, the late count, the count
within 1 m, and the states in the box).

    python examples/experiments/recipe_failures.py inset-headings  # seconds: stored states only
"""

from __future__ import annotations

import argparse
import copy
import csv
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import yaml

BENCHMARK = Path("examples/experiments/benchmark.yaml")
OUT = Path("results/recipe_failures")
GOAL_LOWER, GOAL_UPPER = np.array([3.7, 3.7, 0.45]), np.array([4.3, 4.3, 1.05])
TUNED_FACTOR = 25.0  # results/benchmark/tuning/choice.md: the recipe's factor
VARIANTS = {  # name: (the TTR model's min_speed, the transform's goal_reward, the scale factor)
    "recipe_min_speed_0.5": (0.5, 1000.0, TUNED_FACTOR),
    "recipe_dubins": (1.0, 1000.0, TUNED_FACTOR),
    # the recipe's scale (scale_to_goal makes it goal_reward / phi(start): 25,000 here at x1 is the recipe's
    # 1,000 at x25) with a goal reward that grows with it: 25,000 instead of 1,000
    "recipe_goal_25000": (0.0, 25 * 1000.0, 1.0),
}
PILOT_TASKS = ("tune501", "tune500", "tune502", "tune504")


def experiment() -> object:
    """The benchmark's config, plus the pilot's two variants of the recipe (only the TTR model's ``min_speed``)."""
    from ttr_experiments.config import load_experiment

    raw = yaml.safe_load(BENCHMARK.read_text())
    for name, (min_speed, goal_reward, _factor) in VARIANTS.items():
        reward = copy.deepcopy(raw["rewards"]["recipe"])
        reward["model"]["params"]["min_speed"] = min_speed
        if goal_reward != 1000.0:
            reward["params"]["goal_reward"] = goal_reward
        raw["rewards"][name] = reward
    raw["name"] = OUT.name
    return load_experiment(raw)


def timed_out_runs(learner: str = "PPO") -> list[tuple[str, int, str]]:
    """``(task, seed, stratum)`` of the recipe's benchmark runs under ``learner`` that ended timing out."""
    from ttr_experiments.outcomes import final_evaluations, timed_out
    from ttr_experiments.store import read_results

    found = []
    for (algorithm, stratum), by_reward in final_evaluations(read_results(Path("results/benchmark"))).items():
        for row in by_reward.get("recipe", []) if algorithm == learner else []:
            if timed_out(row):
                found.append((row["task"], int(row["seed"]), stratum))
    return sorted(found)


def _train(job: tuple[str, str, int, str]) -> str:
    from ttr_experiments.config import RunSpec
    from ttr_experiments.training import train_run

    task, reward, seed, out = job
    factor = VARIANTS[reward][2] if reward in VARIANTS else TUNED_FACTOR
    spec = RunSpec(task=task, reward=reward, algorithm="PPO", seed=seed, total_steps=150_000, scale_factor=factor)
    if not (Path(out) / "runs" / f"{spec.run_id}.done").exists():
        train_run(experiment(), spec, Path(out))
    return spec.run_id


def _train_all(jobs: list[tuple[str, str, int, str]]) -> None:
    with ProcessPoolExecutor(2) as pool:
        for run_id in pool.map(_train, jobs):
            print("done", run_id, flush=True)


def _evaluations(path: Path) -> list[tuple[str, ...]]:
    return [(r["step"], r["success_rate"], r["collision_rate"], r["mean_length"]) for r in csv.DictReader(open(path))]


def near_goal_states(runs: list[tuple[str, int, str]], reruns: Path) -> dict[str, np.ndarray]:
    """Per rerun, the number of states of the last third of its training (``<run_id>__late``) and those of
    them within 1 m of the goal's centre, ``(M, 3)`` ``(x, y, theta)`` (``<run_id>__near``): what the
    diagnosis reads, small enough to store (``near_goal.npz``) where the full states are not."""
    found = {}
    for task, seed, _ in runs:
        run_id = f"{task}__recipe__PPO__s{seed}"
        states = np.load(reruns / "states" / f"{run_id}.npz")["states"]
        late = states[states[:, 0] >= states[:, 0].max() * 2 / 3, 1:4]
        found[f"{run_id}__late"] = np.array(len(late))
        found[f"{run_id}__near"] = late[np.hypot(late[:, 0] - 4.0, late[:, 1] - 4.0) < 1.0]
    return found


def diagnosis_markdown(runs: list[tuple[str, int, str]], reruns: Path, near_goal: dict[str, np.ndarray]) -> str:
    """The table of the module docstring, from the reruns' near-goal states and the stored benchmark runs."""
    lines = ["| task | stratum | seed | final success | reproduces the stored run | last third: within 1 m of the goal "
             "| in the goal's position box | of those, heading above the window | their median heading (rad) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for task, seed, stratum in runs:
        run_id = f"{task}__recipe__PPO__s{seed}"
        stored = _evaluations(Path("results/benchmark/runs") / f"{run_id}.csv")
        same = stored == _evaluations(reruns / "runs" / f"{run_id}.csv")
        late, near = int(near_goal[f"{run_id}__late"]), near_goal[f"{run_id}__near"]
        in_box = ((near[:, :2] >= GOAL_LOWER[:2]) & (near[:, :2] <= GOAL_UPPER[:2])).all(1)
        headings = near[in_box, 2]
        above = f"{(headings > GOAL_UPPER[2]).mean():.2f}" if len(headings) else "-"
        median = f"{np.median(headings):.2f}" if len(headings) else "-"
        lines.append(f"| {task} | {stratum} | {seed} | {float(stored[-1][1]):.2f} | {'yes' if same else 'NO'} "
                     f"| {len(near) / late:.2f} | {in_box.sum() / late:.3f} | {above} | {median} |")
    return "\n".join(lines) + "\n"


SAC_REWARDS = ("recipe", "distance_progress")
"""The SAC table's rows per diagnosed run: the recipe's, then the distance's on the same layout and seed."""
SAC_NEAR_M = 2.0
"""The SAC table's radius around the goal's centre for the heading columns (and the stored states)."""


def stored_states_sac(states_dir: Path = Path("results/benchmark/states")) -> dict[str, np.ndarray]:
    """Per timed-out SAC recipe run whose states (and its distance twin's) are in ``states_dir``, and per
    reward of :data:`SAC_REWARDS`: the late count (``<run_id>__late``), the median distance of the last third's
    states to the goal's centre (``__median_m``) and those within :data:`SAC_NEAR_M` (``__near``, ``(M, 3)``)."""
    found = {}
    for task, seed, _ in timed_out_runs("SAC"):
        files = [states_dir / f"{task}__{reward}__SAC__s{seed}.npz" for reward in SAC_REWARDS]
        if not all(f.exists() for f in files):
            continue
        for file in files:
            states = np.load(file)["states"]
            late = states[states[:, 0] >= states[:, 0].max() * 2 / 3, 1:4]
            distance = np.hypot(late[:, 0] - 4.0, late[:, 1] - 4.0)
            found[f"{file.stem}__late"] = np.array(len(late))
            found[f"{file.stem}__median_m"] = np.array(np.median(distance))
            found[f"{file.stem}__near"] = late[distance < SAC_NEAR_M]
    return found


def sac_diagnosed(near_goal: dict[str, np.ndarray]) -> list[tuple[str, int, str]]:
    """The timed-out SAC recipe runs that ``near_goal`` holds, in :func:`timed_out_runs` order."""
    return [run for run in timed_out_runs("SAC") if f"{run[0]}__recipe__SAC__s{run[1]}__late" in near_goal]


def sac_diagnosis_markdown(near_goal: dict[str, np.ndarray]) -> str:
    """``diagnosis_sac.md``: per diagnosed run and reward, where its learner spent the last third of training."""
    lines = ["| task | stratum | seed | reward | final success | last third: median distance to the goal (m) "
             "| within 1 m | in the goal's position box | within 2 m | of those, heading in the window "
             "| heading above it | their median heading (rad) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for task, seed, stratum in sac_diagnosed(near_goal):
        for reward in SAC_REWARDS:
            run_id = f"{task}__{reward}__SAC__s{seed}"
            final = _evaluations(Path("results/benchmark/runs") / f"{run_id}.csv")[-1][1]
            late, near = int(near_goal[f"{run_id}__late"]), near_goal[f"{run_id}__near"]
            within_1m = np.hypot(near[:, 0] - 4.0, near[:, 1] - 4.0) < 1.0
            in_box = ((near[:, :2] >= GOAL_LOWER[:2]) & (near[:, :2] <= GOAL_UPPER[:2])).all(1)
            headings = near[:, 2]
            window = ((headings >= GOAL_LOWER[2]) & (headings <= GOAL_UPPER[2])).mean() if len(near) else None
            cells = ([f"{window:.2f}", f"{(headings > GOAL_UPPER[2]).mean():.2f}", f"{np.median(headings):.2f}"]
                     if window is not None else ["-", "-", "-"])
            lines.append(f"| {task} | {stratum} | {seed} | {reward} | {float(final):.2f} "
                         f"| {float(near_goal[f'{run_id}__median_m']):.2f} | {within_1m.sum() / late:.2f} "
                         f"| {in_box.sum() / late:.3f} | {len(near) / late:.2f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


INSET = Path("results/goal_inset")


def in_box_states(states_dir: Path = INSET / "states") -> dict[str, np.ndarray]:
    """Per run of goal_inset's evaluation grid with stored states: the late count (``<run_id>__late``), the count
    within 1 m of the goal's centre (``__near``) and the last third's states in the goal's position box
    (``__box``, ``(M, 3)``)."""
    found = {}
    for file in sorted(states_dir.glob("*__PPO__s*.npz")):
        if file.name.startswith("tune"):
            continue
        states = np.load(file)["states"]
        late = states[states[:, 0] >= states[:, 0].max() * 2 / 3, 1:4]
        near = np.hypot(late[:, 0] - 4.0, late[:, 1] - 4.0) < 1.0
        in_box = ((late[:, :2] >= GOAL_LOWER[:2]) & (late[:, :2] <= GOAL_UPPER[:2])).all(1)
        found[f"{file.stem}__late"] = np.array(len(late))
        found[f"{file.stem}__near"] = np.array(int(near.sum()))
        found[f"{file.stem}__box"] = late[in_box]
    return found


def arrival_headings_markdown(stored: dict[str, np.ndarray]) -> str:
    """Per reward: its runs, the mean shares of the last third within 1 m and in the position box, and of the
    states in the box (all misses: a state in the box with its heading in the window ends the episode), the share
    heading above the window and their median heading."""
    rewards: dict[str, list[str]] = {}
    for key in stored:
        if key.endswith("__late"):
            run_id = key[: -len("__late")]
            rewards.setdefault(run_id.split("__")[1], []).append(run_id)
    lines = ["| reward | runs | last third: within 1 m of the goal | in the goal's position box | of those, heading "
             "above the window | their median heading (rad) |", "| --- | --- | --- | --- | --- | --- |"]
    for reward, runs in sorted(rewards.items()):
        late = [int(stored[f"{r}__late"]) for r in runs]
        near = np.mean([int(stored[f"{r}__near"]) / n for r, n in zip(runs, late, strict=True)])
        box = np.mean([len(stored[f"{r}__box"]) / n for r, n in zip(runs, late, strict=True)])
        headings = np.concatenate([stored[f"{r}__box"][:, 2] for r in runs])
        lines.append(f"| {reward} | {len(runs)} | {near:.3f} | {box:.4f} | {(headings > GOAL_UPPER[2]).mean():.2f} "
                     f"| {np.median(headings):.2f} |")
    return "\n".join(lines) + "\n"


def inset_headings() -> None:
    stored = in_box_states()
    if not stored:
        raise SystemExit(f"no run of goal_inset has its states in {INSET / 'states'}")
    np.savez_compressed(INSET / "in_box.npz", **stored)
    (INSET / "arrival_headings.md").write_text(arrival_headings_markdown(stored))
    print(f"wrote {INSET / 'arrival_headings.md'} and {INSET / 'in_box.npz'}")


def diagnose_sac() -> None:
    near_goal = stored_states_sac()
    if not near_goal:
        raise SystemExit("no timed-out SAC recipe run has its states in results/benchmark/states")
    OUT.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(OUT / "near_goal_sac.npz", **near_goal)
    (OUT / "diagnosis_sac.md").write_text(sac_diagnosis_markdown(near_goal))
    print(f"wrote {OUT / 'diagnosis_sac.md'} and {OUT / 'near_goal_sac.npz'} ({len(sac_diagnosed(near_goal))} runs)")


def diagnose() -> None:
    runs = timed_out_runs()
    reruns = OUT / "reruns"
    _train_all([(task, "recipe", seed, str(reruns)) for task, seed, _ in runs])
    near_goal = near_goal_states(runs, reruns)
    OUT.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(OUT / "near_goal.npz", **near_goal)
    (OUT / "diagnosis.md").write_text(diagnosis_markdown(runs, reruns, near_goal))
    print(f"wrote {OUT / 'diagnosis.md'} and {OUT / 'near_goal.npz'}")


def pilot() -> None:
    from ttr_experiments.figures import summarize, summary_markdown
    from ttr_experiments.store import merge, read_results

    rewards = ("recipe", *VARIANTS)
    _train_all([(task, reward, seed, str(OUT)) for seed in (0, 1, 2) for task in PILOT_TASKS for reward in rewards])
    merge(OUT)
    (OUT / "summary.md").write_text(summary_markdown(summarize(read_results(OUT))))
    print(f"wrote {OUT / 'results.csv'} and {OUT / 'summary.md'}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    steps = {"diagnose": diagnose, "pilot": pilot, "diagnose-sac": diagnose_sac, "inset-headings": inset_headings}
    parser.add_argument("step", choices=list(steps))
    steps[parser.parse_args().step]()
