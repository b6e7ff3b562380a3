"""Malformed config files (issue 30, classes 3, 9 and 13): one ConfigError naming the file and line,
in bounded time, never a traceback, a hang or a silently kept duplicate."""

import subprocess
import sys
import time

import pytest

from ttr_core.config.schema import read_yaml
from ttr_core.config.yaml_reader import MAX_NODES, short_repr
from ttr_core.errors import ConfigError

LEVEL = "[" + ", ".join(["*{prev}"] * 10) + "]"


def alias_bomb(levels: int = 9) -> str:
    """``levels`` anchors of ten aliases each: 10**levels values from a few hundred bytes."""
    lines = ['l0: &l0 ["x", "x", "x", "x", "x", "x", "x", "x", "x", "x"]']
    lines += [f"l{i}: &l{i} " + LEVEL.format(prev=f"l{i - 1}") for i in range(1, levels)]
    return "\n".join(lines + [f"model: *l{levels - 1}"]) + "\n"


CASES = {
    "alias bomb": (alias_bomb(), f"more than {MAX_NODES:,} values once its aliases are expanded"),
    "inline bomb under solver.settings": (alias_bomb(8).replace("model:", "solver: {name: x, settings: {tol:")
                                          .rstrip("\n") + "}}\n", "aliases are expanded"),
    "self-referencing alias": ("tol: &r [*r]\n", "an alias refers to a value that contains it"),
    "5000-deep nesting": ("a: " + "[" * 5000 + "]" * 5000 + "\n", "nested too deeply"),
    "150-deep mappings": ("a: " + "{b: " * 150 + "1" + "}" * 150 + "\n", "nested more than 100 levels"),
    "duplicate key": ("model: {name: dubins}\nmodel: {name: isotropic}\n",
                      "line 2: the key 'model' appears twice in one mapping (first on line 1)"),
    "duplicate nested key": ("grid: {lower: [0], lower: [1]}\n", "the key 'lower' appears twice"),
    "not a mapping": ("- 1\n- 2\n", "must hold a mapping; got list"),
}


@pytest.mark.parametrize("name", CASES)
def test_malformed_yaml_is_one_clear_error_in_bounded_time(tmp_path, name):
    """Each case raises ConfigError with its reason, in well under a second or two."""
    text, reason = CASES[name]
    path = tmp_path / "config.yaml"
    path.write_text(text)
    started = time.perf_counter()
    with pytest.raises(ConfigError, match="config file") as caught:
        read_yaml(path)
    assert reason in str(caught.value)
    assert time.perf_counter() - started < 10.0


def test_non_utf8_and_non_regular_files_are_refused(tmp_path):
    """Latin-1 bytes name the byte; a folder or FIFO named like a config is not read (no hang)."""
    import os

    latin = tmp_path / "latin.yaml"
    latin.write_bytes("model: {name: caf\xe9}\n".encode("latin-1"))
    with pytest.raises(ConfigError, match=r"is not UTF-8 text \(byte 17"):
        read_yaml(latin)
    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="is not a regular file"):
        read_yaml(fifo)
    with pytest.raises(ConfigError, match="is not a regular file"):
        read_yaml(tmp_path)


def test_merge_keys_and_shared_anchors_still_work(tmp_path):
    """A YAML merge key and an anchor used a few times are ordinary configs, not errors."""
    path = tmp_path / "ok.yaml"
    path.write_text("base: &b {lower: [0, 0], upper: [1, 1]}\ngrid: {<<: *b, shape: [5, 5]}\nother: *b\n")
    data = read_yaml(path)
    assert data["grid"] == {"lower": [0, 0], "upper": [1, 1], "shape": [5, 5]} and data["other"]["upper"] == [1, 1]


def test_short_repr_is_bounded_for_huge_and_self_containing_values():
    """Rendering a value for a message costs little, however large, and survives cycles."""
    huge = [[list(range(1000))] * 1000] * 1000
    started = time.perf_counter()
    text = short_repr(huge)
    assert time.perf_counter() - started < 0.1 and len(text) <= 203
    loop = []
    loop.append(loop)
    assert len(short_repr(loop)) <= 203


def test_ttr_check_on_an_alias_bomb_exits_2_with_one_line(tmp_path):
    """The CLI turns it into one `ttr: error:` line and exit status 2, not a traceback."""
    path = tmp_path / "bomb.yaml"
    path.write_text(alias_bomb())
    run = subprocess.run([sys.executable, "-m", "ttr_core.cli", "check", str(path)], capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr and run.stderr.strip().startswith("ttr: error:")


@pytest.mark.parametrize("name", ["../../victim", "/abs/path", ".hidden", "a__b", "a/b", "x" * 101, "tab\tname"])
def test_an_experiment_name_that_would_leave_the_output_folder_is_refused(name):
    """Task, reward, algorithm and experiment names become file names: a path is refused at load time
    (before, a task named ../../victim wrote and truncated a file outside the output folder)."""
    import yaml

    from ttr_experiments import load_experiment

    base = yaml.safe_load(open("examples/experiments/smoke.yaml"))
    for section in ("tasks", "rewards", "algorithms"):
        config = yaml.safe_load(yaml.safe_dump(base))
        config[section][name] = config[section].pop(next(iter(config[section])))
        with pytest.raises(ConfigError, match="becomes part of a file name"):
            load_experiment(config)
    with pytest.raises(ConfigError, match="becomes part of a file name"):
        load_experiment({**base, "name": name})
