"""Run records: a finished run keeps its settings, and a resumed experiment never mixes settings."""

import csv
import dataclasses

import pytest
import yaml

pytest.importorskip("stable_baselines3")

from ttr_core.errors import ConfigError  # noqa: E402
from ttr_experiments import load_experiment, run_specs  # noqa: E402
from ttr_experiments.executors import run_experiment  # noqa: E402
from ttr_experiments.portable import portable_config  # noqa: E402
from ttr_experiments.records import marker_text, read_marker, run_settings, stale_runs  # noqa: E402

SMOKE = "examples/experiments/smoke.yaml"


def _config(tmp_path, scale=0.5, **changes):
    data = yaml.safe_load(open(SMOKE))
    data.update(output=str(tmp_path / "out"), total_steps=512, eval_every=512, **changes)
    data["rewards"] = {"ttr": {"transform": "ttr", "params": {"scale": scale}}}
    return load_experiment(data)


def _mark(out, config, spec, text=None):
    (out / "runs").mkdir(parents=True, exist_ok=True)
    (out / "runs" / f"{spec.run_id}.done").write_text(text if text is not None else
                                                       marker_text(run_settings(config, spec)))


def test_a_changed_reward_stops_the_experiment_and_retrain_stale_moves_the_old_run_aside(tmp_path):
    """A real run records its settings; after the reward's scale is edited, resuming refuses with the
    run and the change named and leaves the results as they were; --retrain-stale moves the old
    run into superseded/ and trains it at the new scale."""
    out = tmp_path / "out"
    first = _config(tmp_path, scale=0.5)
    run_experiment(first, workers=1)
    marker = out / "runs" / "car__ttr__PPO__s0.done"
    settings = read_marker(marker)
    assert settings["reward"] == {"transform": "ttr", "params": {"scale": 0.5}}
    assert settings["seed"] == 0 and settings["total_steps"] == 512 and settings["scale_factor"] == 1.0
    assert isinstance(settings["task"]["ttr_config"], dict)  # the file by its contents
    results = (out / "results.csv").read_bytes()

    edited = _config(tmp_path, scale=0.25)
    with pytest.raises(ConfigError, match=r"car__ttr__PPO__s0: reward\.params\.scale: 0\.5 -> 0\.25") as error:
        run_experiment(edited, workers=1)
    assert "--retrain-stale" in str(error.value) and error.value.field == "runs"
    assert (out / "results.csv").read_bytes() == results and read_marker(marker) == settings

    run_experiment(edited, workers=1, retrain_stale=True)
    [old] = list((out / "superseded").iterdir())
    assert read_marker(old / "runs" / "car__ttr__PPO__s0.done") == settings
    assert (old / "runs" / "car__ttr__PPO__s0.csv").exists() and (old / "states" / "car__ttr__PPO__s0.npz").exists()
    assert read_marker(marker)["reward"]["params"]["scale"] == 0.25
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert {r["scale"] for r in rows} == {"0.25"}


def test_a_tuned_factor_that_moves_makes_the_evaluation_runs_stale(tmp_path):
    """The scale factor a tuning chose is part of the record: a run at x5 is stale once the choice is x25."""
    config = _config(tmp_path)
    out = tmp_path / "out"
    [spec] = run_specs(config)
    _mark(out, config, dataclasses.replace(spec, scale_factor=5.0))
    assert stale_runs(out, config, [dataclasses.replace(spec, scale_factor=5.0)]) == {}
    assert stale_runs(out, config, [dataclasses.replace(spec, scale_factor=25.0)]) == {
        "car__ttr__PPO__s0": ["scale_factor: 5.0 -> 25.0"]}


def test_labels_and_inlined_files_do_not_make_a_run_stale_but_learning_settings_do(tmp_path):
    """A task's stratum only labels rows; a Ray worker's inlined ttr_config is the same file; the
    evaluation settings, the step budget and the seed's algorithm kwargs all count."""
    config = _config(tmp_path)
    out = tmp_path / "out"
    [spec] = run_specs(config)
    _mark(out, config, spec)
    data = config.model_dump(by_alias=True)
    data["tasks"]["car"]["stratum"] = "open"
    assert stale_runs(out, load_experiment(data), [spec]) == {}
    assert stale_runs(out, load_experiment(portable_config(config)), [spec]) == {}
    assert stale_runs(out, _config(tmp_path, eval_episodes=7), [spec])["car__ttr__PPO__s0"] == ["eval_episodes: 4 -> 7"]
    data = config.model_dump(by_alias=True)
    data["algorithms"]["PPO"]["kwargs"]["n_steps"] = 32
    [change] = stale_runs(out, load_experiment(data), [spec])["car__ttr__PPO__s0"]
    assert change.startswith("algorithm.kwargs.n_steps: ") and change.endswith("-> 32")


def test_old_markers_are_taken_as_they_are_and_a_corrupted_one_is_named(tmp_path):
    """A marker from before the record (``done``) is not checked; a garbled one is one clear error."""
    config = _config(tmp_path)
    out = tmp_path / "out"
    [spec] = run_specs(config)
    _mark(out, config, spec, "done\n")
    assert stale_runs(out, _config(tmp_path, scale=9.0), [spec]) == {}
    _mark(out, config, spec, '{"settings": [1, 2')
    with pytest.raises(ConfigError, match=r"car__ttr__PPO__s0\.done: not a run's done marker .*delete it"):
        stale_runs(out, config, [spec])


def _finished_tuning(tmp_path):
    """A config with a tuning (factors 0.5 and 2 on task ``tune``) whose runs are finished, x2 winning, with no
    tuning/results.csv yet; returns the config and its output folder."""
    from ttr_experiments import tuning

    data = yaml.safe_load(open(SMOKE))
    data.update(output=str(tmp_path / "out"), total_steps=512, eval_every=512)
    data["tasks"]["tune"] = dict(data["tasks"]["car"])
    data["rewards"] = {"ttr": {"transform": "ttr", "params": {"scale": 0.5}}}
    data["tuning"] = {"tasks": ["tune"], "factors": [0.5, 2.0]}
    config = load_experiment(data)
    out = tmp_path / "out"
    for spec in tuning.tuning_specs(config):
        _mark(out / tuning.FOLDER, config, spec)
        success = 1.0 if spec.scale_factor == 2.0 else 0.0
        with open(out / tuning.FOLDER / "runs" / f"{spec.run_id}.csv", "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["task", "reward", "algorithm", "seed", "step", "success_rate", "collision_rate",
                             "mean_length", "mean_return", "wall_s", "scale", "stratum"])
            writer.writerow([spec.task, spec.label, "PPO", 0, 512, success, 0.0, 10, 0.0, 1.0, 0.5, ""])
    return config, out


def test_the_header_counts_the_runs_a_completed_tuning_makes_stale(tmp_path, capsys):
    """With the tuning already complete, the stale check at its chosen factors runs before the header,
    so ``N to run now`` counts the runs that ``retrain_stale`` sets aside (it read 0 before)."""
    from ttr_experiments import tuning
    from ttr_experiments.store import merge

    config, out = _finished_tuning(tmp_path)
    merge(out / tuning.FOLDER)
    [spec] = run_specs(config)
    _mark(out, config, dataclasses.replace(spec, scale_factor=0.5))  # trained at the old choice
    (out / "runs" / f"{spec.run_id}.csv").write_text("task\n")
    run_experiment(config, workers=1, retrain_stale=True)
    header = next(line for line in capsys.readouterr().err.splitlines() if "to run now" in line)
    assert "3 runs (2 of them tuning), 2 done, 1 to run now" in header
    assert read_marker(out / "runs" / f"{spec.run_id}.done")["scale_factor"] == 2.0
    assert list((out / "superseded").glob(f"*/runs/{spec.run_id}.done"))


def test_a_complete_tuning_whose_results_csv_is_missing_still_chooses(tmp_path, capsys):
    """Tuning runs that finished elsewhere (copied into tuning/runs, no tuning/results.csv yet) count: the
    experiment merges them, writes the choice and goes on to the evaluation grid."""
    from ttr_experiments import tuning

    config, out = _finished_tuning(tmp_path)
    assert not (out / tuning.FOLDER / "results.csv").exists()
    run_experiment(config, workers=1, limit=0)
    err = capsys.readouterr().err
    assert "tuning: scale factors in" in err and "3 runs (2 of them tuning), 2 done, 0 to run now" in err
    assert "| ttr | PPO | 0.00 (1) | 1.00 (1) | x2 |" in (out / tuning.FOLDER / "choice.md").read_text()
