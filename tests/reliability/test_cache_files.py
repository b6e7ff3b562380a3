"""The cache and its folder (issue 30, classes 5 to 8): it owns only what it can prove it wrote, never
deletes or overwrites anything else, recomputes every corrupt entry of its own, is never blocked or hung
by odd files, and sweeps the temporary files of killed writers."""

import json
import os
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest

from tests.core.artifact.test_cache_hardening import PROBLEM, _solve_into_read_only_folder, rewrite
from ttr_core.artifact.base import has_marker
from ttr_core.artifact.cache import CacheCorruptedWarning, CacheWriteWarning, TTRCache
from ttr_core.artifact.load import load_ttr
from ttr_core.errors import CacheError
from ttr_core.pipeline import TTRProblem

KEY = TTRProblem.from_config(PROBLEM).key


def solve(folder):
    """solve_cached into ``folder``; returns ``(ttr, hit, warning messages)``."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ttr, hit = TTRProblem.from_config(PROBLEM).solve_cached(TTRCache(folder))
    return ttr, hit, [str(w.message) for w in caught]


def cli(*args, timeout=60):
    """The CLI in a subprocess (for what could hang)."""
    return subprocess.run([sys.executable, "-m", "ttr_core.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def run_cli(capsys, *args):
    """The CLI in this process: ``(exit code, stdout, stderr)``."""
    from ttr_core.cli.main import main

    capsys.readouterr()
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_a_users_archive_named_like_a_key_is_never_deleted_or_overwritten(tmp_path, capsys):
    """A user's np.savez file at <key>.npz: solve returns the TTR uncached with a warning, list marks it,
    clear leaves it; its bytes never change (before, solve deleted it as corrupted and clear removed it)."""
    foreign = tmp_path / f"{KEY}.npz"
    np.savez(foreign, weights=np.arange(5.0))
    before = foreign.read_bytes()
    ttr, hit, messages = solve(tmp_path)
    assert not hit and ttr.grid.shape == (11, 11)
    assert any("not a file the cache wrote" in m for m in messages)
    code, out, _ = run_cli(capsys, "--cache-dir", str(tmp_path), "cache", "list")
    assert code == 0 and f"{KEY}.npz: not written by the cache, left alone" in out
    code, out, _ = run_cli(capsys, "--cache-dir", str(tmp_path), "cache", "clear")
    assert code == 0 and "left alone 1 files" in out
    assert foreign.read_bytes() == before


KINDS = ("fifo", "folder", "dangling link", "looping link")


def test_odd_files_at_entry_paths_neither_block_nor_hang_solve_list_or_clear(tmp_path):
    """A FIFO, a folder, a dangling and a looping link, each named like the entry of its own problem: the
    solves, list and clear all finish (in subprocesses with a timeout: a FIFO opened for reading would block
    forever), and every one of those files stays."""
    problems = [{**PROBLEM, "goal": {**PROBLEM["goal"], "radius": 0.2 + 0.01 * i}} for i in range(len(KINDS))]
    paths = [tmp_path / f"{TTRProblem.from_config(p).key}.npz" for p in problems]
    for kind, path in zip(KINDS, paths, strict=True):
        if kind == "fifo":
            os.mkfifo(path)
        elif kind == "folder":
            path.mkdir()
        elif kind == "dangling link":
            path.symlink_to(tmp_path / "nowhere.npz")
        else:
            path.symlink_to(path)
    script = ("import json, sys, warnings; warnings.simplefilter('ignore'); from ttr_core.artifact.cache import TTRCache; "
              "from ttr_core.pipeline import TTRProblem; "
              "print([TTRProblem.from_config(p).solve_cached(TTRCache(sys.argv[1]))[1] for p in json.loads(sys.argv[2])])")
    run = subprocess.run([sys.executable, "-c", script, str(tmp_path), json.dumps(problems)], capture_output=True,
                         text=True, timeout=60)
    assert run.returncode == 0 and run.stdout.strip() == "[False, False, False, False]", run.stderr[-800:]
    for action in ("list", "clear"):
        result = cli("--cache-dir", str(tmp_path), "cache", action, timeout=30)
        assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr[-800:]
    assert all(os.path.lexists(path) for path in paths)


def corrupt(path, how):
    """Damage a cache entry the way the probe did."""
    if how == "nested metadata":
        rewrite(path, metadata=np.array("[" * 100_000 + "]" * 100_000))
    elif how == "array format_version":
        rewrite(path, format_version=np.arange(3))
    elif how == "header byte":
        data = bytearray(path.read_bytes())
        at = data.index(b"{'descr'", 200)  # the values member's header, after the marker's and metadata's
        data[at + 1] = ord("(")
        path.write_bytes(bytes(data))
    elif how in ("model list", "grid string"):
        with np.load(path) as data:
            meta = json.loads(str(data["metadata"]))
        meta["model" if how == "model list" else "grid"] = [1] if how == "model list" else "abc"
        rewrite(path, metadata=np.array(json.dumps(meta)))
    elif how == "missing values":
        with np.load(path) as data:
            members = {k: data[k] for k in data.files if k != "values"}
        with open(path, "wb") as fh:
            np.savez(fh, **members)
    elif how == "wrong hash":
        with np.load(path) as data:
            meta = json.loads(str(data["metadata"]))
        meta["content_hash"] = "0" * 64
        rewrite(path, metadata=np.array(json.dumps(meta)))
    elif how == "float32 values":
        with np.load(path) as data:
            values = data["values"]
        rewrite(path, values=values.astype(np.float32))
    elif how == "truncated":
        path.write_bytes(path.read_bytes()[:300])


CORRUPTIONS = ["nested metadata", "array format_version", "header byte", "model list", "grid string",
               "missing values", "wrong hash", "float32 values", "truncated"]


@pytest.mark.parametrize("how", CORRUPTIONS)
def test_every_corrupt_entry_of_the_cache_is_reported_in_one_line_and_recomputed(tmp_path, capsys, how):
    """load_ttr raises CacheError (no RecursionError, TypeError or TokenError); list says "corrupted"
    instead of describing it as valid, `ttr info` exits 2 with one line, and a solve recomputes and rewrites it."""
    good, _, _ = solve(tmp_path)
    path = TTRCache(tmp_path).path(KEY)
    corrupt(path, how)
    assert has_marker(path)  # still the cache's own
    with pytest.raises(CacheError):
        load_ttr(path)
    code, out, _ = run_cli(capsys, "--cache-dir", str(tmp_path), "cache", "list")
    assert code == 0 and f"{KEY}" in out and "corrupted" in out
    code, _, err = run_cli(capsys, "info", str(path))
    assert code == 2 and err.startswith("ttr: error:") and len(err.strip().splitlines()) == 1
    with pytest.warns(CacheCorruptedWarning):
        again, hit = TTRProblem.from_config(PROBLEM).solve_cached(TTRCache(tmp_path))
    assert not hit and np.array_equal(again.values, good.values)
    assert load_ttr(path).content_hash == good.content_hash  # replaced by a valid entry


def test_a_corrupt_entry_in_a_read_only_cache_is_recomputed_not_fatal(tmp_path):
    """Before, solve failed with 'Read-only file system' trying to delete the corrupt entry."""
    folder = tmp_path / "ro"
    folder.mkdir()
    solve(folder)
    corrupt(TTRCache(folder).path(KEY), "truncated")
    result = _solve_into_read_only_folder(folder)
    assert result["hit"] is False and result["phi"] == pytest.approx(0.5, abs=0.05)
    assert len(result["warnings"]) == 1  # could not cache the recomputed TTR


def test_clear_sweeps_the_temporary_files_of_killed_writers_but_not_fresh_ones(tmp_path, capsys):
    """An orphaned .<key>.npz.*.tmp older than a minute is removed by clear and shown by list; a fresh one
    (a writer may be at work) and a user's .tmp file are kept."""
    solve(tmp_path)
    orphan, fresh = tmp_path / f".{KEY}.npz.abc123.tmp", tmp_path / f".{KEY}.npz.def456.tmp"
    mine = tmp_path / "notes.tmp"
    for path in (orphan, fresh, mine):
        path.write_bytes(b"x" * 1000)
    old = time.time() - 3600
    os.utime(orphan, (old, old))
    os.utime(mine, (old, old))
    assert "2 temporary files" in run_cli(capsys, "--cache-dir", str(tmp_path), "cache", "list")[1]
    out = run_cli(capsys, "--cache-dir", str(tmp_path), "cache", "clear")[1]
    assert "removed 2 files" in out and "kept 1 temporary files" in out
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([fresh.name, mine.name])


def test_a_failed_put_over_a_foreign_file_raises_file_exists(tmp_path):
    """put() refuses to replace a file it did not write (solve_cached turns this into CacheWriteWarning)."""
    np.savez(tmp_path / f"{KEY}.npz", a=np.zeros(1))
    ttr, _, _ = solve(tmp_path / "elsewhere")
    with pytest.raises(FileExistsError, match="not a file the cache wrote"):
        TTRCache(tmp_path).put(KEY, ttr)
    with pytest.warns(CacheWriteWarning):
        TTRProblem.from_config(PROBLEM).solve_cached(TTRCache(tmp_path))
