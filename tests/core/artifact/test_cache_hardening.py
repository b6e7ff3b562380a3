"""The cache never loses a solve, never deletes what it does not own, and refuses forged or hostile files."""

import json
import os
import threading
import zipfile

import numpy as np
import pytest

from ttr_adapters.batch import load_reference
from ttr_core.artifact.cache import CacheCorruptedWarning, CacheWriteWarning, TTRCache
from ttr_core.artifact.load import load_ttr
from ttr_core.artifact.ttr import TTRFunction
from ttr_core.errors import CacheError, ConfigError
from ttr_core.pipeline import TTRProblem
from ttr_core.problem.grid import Grid

PROBLEM = {
    "model": {"name": "isotropic", "params": {"dim": 2}},
    "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [11, 11]},
    "goal": {"type": "ball", "center": [0, 0], "radius": 0.25},
}


def small_ttr():
    grid = Grid((0.0, 0.0), (1.0, 1.0), (4, 4))
    return TTRFunction(np.arange(16.0).reshape(4, 4), grid)


READ_ONLY_CHECK = """
import json, sys, warnings
import numpy as np
from ttr_core.artifact.cache import CacheWriteWarning, TTRCache
from ttr_core.pipeline import TTRProblem
folder = sys.argv[1]
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    ttr, hit = TTRProblem.from_config(json.loads(sys.argv[2])).solve_cached(TTRCache(folder))
named = [str(w.message) for w in caught if issubclass(w.category, CacheWriteWarning) and folder in str(w.message)]
print(json.dumps({"hit": hit, "phi": float(ttr(np.array([0.75, 0.0]))), "warnings": named}))
"""


def _solve_into_read_only_folder(folder):
    """Run READ_ONLY_CHECK with ``folder`` read-only: by its mode bits for a normal user, and
    for root (who ignores mode bits, as in CI) on a read-only bind mount in a private mount
    namespace (``unshare -m``)."""
    import subprocess
    import sys

    args = [sys.executable, "-c", READ_ONLY_CHECK, str(folder), json.dumps(PROBLEM)]
    if os.geteuid() != 0:
        folder.chmod(0o500)
        try:
            out = subprocess.run(args, capture_output=True, text=True)
        finally:
            folder.chmod(0o700)
    else:
        quoted = " ".join(f"'{a}'" for a in args)
        script = (f"{{ mount --bind {folder} {folder} && mount -o remount,bind,ro {folder}; }} || "
                  f"{{ echo 'no read-only bind mount' >&2; exit 4; }}; "
                  f"if touch {folder}/probe 2>/dev/null; then echo 'the mount is writable' >&2; exit 3; fi; "
                  f"exec {quoted}")
        out = subprocess.run(["unshare", "-m", "sh", "-c", script], capture_output=True, text=True)
    assert out.returncode == 0, f"the read-only check could not run: {out.stderr[-2000:]}"
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_read_only_cache_returns_the_solve_with_a_warning(tmp_path):
    """A solve whose cache folder is read-only is returned, with one CacheWriteWarning naming the folder."""
    folder = tmp_path / "ro"
    folder.mkdir()
    result = _solve_into_read_only_folder(folder)
    assert len(result["warnings"]) == 1
    assert result["hit"] is False and result["phi"] == pytest.approx(0.5, abs=0.05)
    assert list(folder.iterdir()) == []  # nothing was written, not even a temp file


def test_unwritable_cache_path_returns_the_solve_with_a_warning(tmp_path):
    """A cache 'folder' that is a file (so nothing can be written under it, even as root) keeps the solve."""
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("x")
    with pytest.warns(CacheWriteWarning, match="could not be cached"):
        ttr, hit = TTRProblem.from_config(PROBLEM).solve_cached(TTRCache(blocker / "cache"))
    assert not hit and ttr.grid.shape == (11, 11)


def test_clear_deletes_only_the_cache_entries(tmp_path):
    """ttr cache clear removes <key>.npz entries and leaves other .npz files in the folder alone."""
    cache = TTRCache(tmp_path)
    key = TTRProblem.from_config(PROBLEM).key
    cache.put(key, small_ttr())
    for name in ("my_experiment_results.npz", "weights.npz"):
        np.savez(tmp_path / name, a=np.zeros(2))
    assert [p.name for p in cache.entries()] == [f"{key}.npz"]
    assert cache.clear() == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["my_experiment_results.npz", "weights.npz"]


def test_a_path_is_never_taken_for_a_key(tmp_path, monkeypatch):
    """load_reference('../victim') neither loads nor deletes ../victim.npz; path() refuses non-keys."""
    cache_dir = tmp_path / "cache"
    cache_dir.mkdir()
    monkeypatch.setenv("TTR_CACHE_DIR", str(cache_dir))
    victim = tmp_path / "victim.npz"
    victim.write_bytes(b"precious, not an artifact")
    with pytest.raises(ConfigError, match="neither a .npz file nor a key"):
        load_reference("../victim")
    assert victim.read_bytes() == b"precious, not an artifact"
    with pytest.raises(CacheError, match="not a TTR cache key"):
        TTRCache(cache_dir).path("../victim")
    assert TTRCache(cache_dir).get("../victim") is None


def test_threads_writing_the_same_key_do_not_collide(tmp_path):
    """80 concurrent puts of one key all succeed and leave one valid entry and no temporary file."""
    cache, key, ttr = TTRCache(tmp_path), "0" * 32, small_ttr()
    errors = []

    def put():
        try:
            cache.put(key, ttr)
        except Exception as exc:  # noqa: BLE001 (collected for the assertion)
            errors.append(exc)

    threads = [threading.Thread(target=put) for _ in range(80)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert cache.get(key).content_hash == ttr.content_hash
    assert [p.name for p in tmp_path.iterdir()] == [f"{key}.npz"]


def rewrite(path, **changes):
    """Rewrite an artifact's members, replacing some, the marker first: an entry the cache wrote, corrupted."""
    with np.load(path) as data:
        members = {k: data[k] for k in data.files}
    members.update(changes)
    with open(path, "wb") as fh:
        np.savez(fh, **members)


@pytest.mark.parametrize("metadata", [
    json.dumps([1, 2, 3]),
    json.dumps({"kind": "grid", "grid": {"lower": [0, 0], "upper": [1, 1], "shape": [4, 4], "periodic": [],
                                         "colour": "red"}}),
    json.dumps({"kind": "grid", "grid": {"lower": [0, 0], "upper": [1, 1], "shape": [1, 4]}}),
], ids=["json-list", "extra-grid-key", "one-point-grid"])
def test_malformed_metadata_is_a_cache_error_and_the_entry_is_dropped(tmp_path, metadata):
    """cache.get of an entry with malformed metadata warns, deletes the entry and returns None."""
    cache, key = TTRCache(tmp_path), "1" * 32
    cache.put(key, small_ttr())
    rewrite(cache.path(key), metadata=np.array(metadata))
    with pytest.raises(CacheError):
        load_ttr(cache.path(key))
    with pytest.warns(CacheCorruptedWarning):
        assert cache.get(key) is None
    assert not cache.path(key).exists()


def test_a_forged_shape_is_refused_before_it_is_read(tmp_path):
    """A values header claiming 512 GB raises CacheError instead of allocating."""
    path = small_ttr().save(tmp_path / "a.npz")
    with zipfile.ZipFile(path) as z:
        members = {name: z.read(name) for name in z.namelist()}
    header = np.lib.format.header_data_from_array_1_0(np.zeros((4, 4)))
    header["shape"] = (2**18, 2**18)  # 512 GiB of float64
    import io

    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(buf, header)
    members["values.npy"] = buf.getvalue() + members["values.npy"][len(buf.getvalue()):]
    with zipfile.ZipFile(path, "w") as z:
        for name, blob in members.items():
            z.writestr(name, blob)
    with pytest.raises(CacheError, match="claims shape"):
        load_ttr(path)


def test_a_deflate_bomb_is_refused_by_its_unpacked_size(tmp_path, monkeypatch):
    """A member that unpacks beyond TTR_MAX_ARTIFACT_MB raises CacheError naming the limit."""
    path = tmp_path / "bomb.npz"
    with open(path, "wb") as fh:
        np.savez_compressed(fh, metadata=np.array("{}"), values=np.zeros(2**21))  # 16 MiB of zeros, tiny on disk
    monkeypatch.setenv("TTR_MAX_ARTIFACT_MB", "1")
    with pytest.raises(CacheError, match="TTR_MAX_ARTIFACT_MB"):
        load_ttr(path)


def test_a_newer_format_version_is_refused(tmp_path):
    """A file that records a newer format version raises CacheError saying to upgrade."""
    path = small_ttr().save(tmp_path / "a.npz")
    assert load_ttr(path).content_hash == small_ttr().content_hash
    rewrite(path, format_version=np.array(99))
    with pytest.raises(CacheError, match="format version 99"):
        load_ttr(path)
