"""First contact with the CLI: --version, options after the command, check, info, cache list, --force, file errors."""

import os
import re
import subprocess
import sys
import time

import pytest

from ttr_core.cli.main import main
from ttr_core.errors import ConfigError
from ttr_core.pipeline import TTRProblem
from ttr_core.problem.grid import Grid
from ttr_core.solve.estimate import MAX_SOLVE_GB_ENV, check_solve_size, estimate_cells

CONFIG = "examples/point_ttr.yaml"


def test_version_names_the_installed_distribution():
    """`ttr --version` prints the installed ttr-shaping version and exits 0."""
    done = subprocess.run([sys.executable, "-m", "ttr_core.cli", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and re.fullmatch(r"ttr-shaping \d+\.\d+\.\d+\S*\n", done.stdout)


def test_cache_dir_works_before_and_after_the_command(tmp_path, capsys):
    """--cache-dir given after the command, or before it, puts the entry in that folder."""
    after, before = tmp_path / "after", tmp_path / "before"
    assert main(["solve", CONFIG, "--cache-dir", str(after)]) == 0
    assert main(["--cache-dir", str(before), "solve", CONFIG]) == 0
    assert len(list(after.glob("*.npz"))) == 1 and len(list(before.glob("*.npz"))) == 1


def test_check_validates_and_estimates_without_solving(tmp_path, capsys):
    """`ttr check` reports cells, memory and whether the config is cached, and writes nothing."""
    assert main(["check", CONFIG, "--cache-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "valid" in out and "1,681 cells" in out and "cached: no" in out
    assert not list(tmp_path.glob("*.npz"))
    main(["solve", CONFIG, "--cache-dir", str(tmp_path)])
    capsys.readouterr()
    main(["check", CONFIG, "--cache-dir", str(tmp_path)])
    assert "cached: yes" in capsys.readouterr().out


def test_force_solves_again_and_info_and_cache_list_describe_the_artifact(tmp_path, capsys):
    """--force re-solves a cached config; `ttr info` and `ttr cache list` name the model and the grid."""
    artifact = tmp_path / "point.npz"
    main(["solve", CONFIG, "--cache-dir", str(tmp_path / "c"), "-o", str(artifact)])
    main(["solve", CONFIG, "--cache-dir", str(tmp_path / "c"), "--force"])
    assert capsys.readouterr().out.splitlines()[-5].startswith("solved in")  # not "loaded from cache"
    assert main(["info", str(artifact)]) == 0
    info = capsys.readouterr().out
    assert "Isotropic" in info and "[41, 41]" in info and "values: float64 [41, 41], min 0" in info
    assert main(["cache", "list", "--cache-dir", str(tmp_path / "c")]) == 0
    listing = capsys.readouterr().out
    assert "Isotropic" in listing and "[41, 41]" in listing and "lax_friedrichs" in listing


@pytest.mark.parametrize("args", [["info", "no/such/file.npz"], ["solve", "examples"], ["check", "missing.yaml"]])
def test_missing_files_and_directories_give_one_line_and_status_2(args, capsys):
    """A missing file or a directory given as a file: exit status 2 and one 'ttr: error:' line, no traceback."""
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("ttr: error:") and len(err.strip().splitlines()) == 1


def test_an_oversized_grid_is_refused_before_allocating():
    """A 5000 x 5000 x 500 grid is refused at once, naming grid.shape and the setting that raises the limit."""
    config = {"model": {"name": "dubins"}, "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
              "grid": {"lower": [-2, -2, 0], "upper": [2, 2, 6.28], "shape": [5000, 5000, 500], "periodic": [2]}}
    start = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"grid.shape.*12,500,000,000 cells.*\${MAX_SOLVE_GB_ENV}") as info:
        TTRProblem.from_config(config).solve()
    assert info.value.field == "grid.shape" and time.perf_counter() - start < 5
    config["grid"]["shape"] = [2**63 - 1, 2**63 - 1, 8]  # no int64 overflow on the way
    with pytest.raises(ConfigError, match="grid.shape"):
        TTRProblem.from_config(config).solve()


def test_the_memory_limit_is_a_setting(monkeypatch):
    """$TTR_MAX_SOLVE_GB lowers the limit; a value that is not a positive number is a clear error."""
    grid = Grid((0, 0), (1, 1), (201, 201))
    monkeypatch.setenv(MAX_SOLVE_GB_ENV, "0.001")
    with pytest.raises(ConfigError, match="more than the limit of 0.0 GB"):
        check_solve_size(grid)
    monkeypatch.setenv(MAX_SOLVE_GB_ENV, "lots")
    with pytest.raises(ConfigError, match="'lots' is not a positive number"):
        check_solve_size(grid)
    monkeypatch.delenv(MAX_SOLVE_GB_ENV)
    assert check_solve_size(grid).cells == 201 * 201


def test_a_decomposition_counts_its_largest_subsystem():
    """The estimate of a decomposed solve is that of its largest subsystem grid, not the full grid."""
    grid = Grid((0,) * 6, (1,) * 6, (41, 41, 41, 41, 11, 11))
    full, split = estimate_cells(grid, None), estimate_cells(grid, ((0, 1, 4, 5), (2, 3, 4, 5)))
    assert split.shape == (41, 41, 11, 11) and split.cells * 41 * 41 == full.cells


def test_env_var_name_is_documented():
    """docs/cli.md names the memory-limit setting."""
    assert MAX_SOLVE_GB_ENV in open(os.path.join("docs", "cli.md")).read()


@pytest.mark.parametrize("option, match", [
    (["--dims", "0,9"], "--dims '0,9': give two different state dimensions in 0..1"),
    (["--dims", "x"], "--dims 'x'"),
    (["--dims", "0"], "--dims '0'"),
    (["--slice-dim", "7"], "--slice-dim 7: give a dimension in 0..1"),
    (["--slices", "a,b"], "--slices 'a,b'"),
])
def test_plot_options_are_checked_before_solving(tmp_path, capsys, option, match):
    """Bad --dims, --slice-dim or --slices give one 'ttr: error:' line naming the option, and status 2."""
    assert main(["plot", CONFIG, "-o", str(tmp_path / "p.png"), "--cache-dir", str(tmp_path), *option]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ttr: error: ") and match in err and not list(tmp_path.glob("*.npz"))


def test_plot_without_extension_reports_the_file_it_writes(tmp_path, capsys):
    """-o out/noext writes out/noext.png and says so."""
    pytest.importorskip("matplotlib")
    assert main(["plot", CONFIG, "-o", str(tmp_path / "noext"), "--cache-dir", str(tmp_path)]) == 0
    assert str(tmp_path / "noext.png") in capsys.readouterr().out and (tmp_path / "noext.png").exists()


def test_solve_says_when_the_solver_is_the_default(tmp_path, capsys):
    """A config without a solver section is solved by semi_lagrangian, and `ttr solve` says it is the default."""
    config = tmp_path / "nosolver.yaml"
    config.write_text("model: {name: isotropic}\ngrid: {lower: [-1, -1], upper: [1, 1], shape: [21, 21]}\n"
                      "goal: {type: ball, center: [0.5, 0.5], radius: 0.2}\n")
    main(["solve", str(config), "--cache-dir", str(tmp_path)])
    assert "semi_lagrangian" in capsys.readouterr().out.split("(the default")[0].splitlines()[-1]
    main(["solve", CONFIG, "--cache-dir", str(tmp_path)])
    assert "(the default" not in capsys.readouterr().out


def test_verbose_logs_solves_and_cache_use_and_is_silent_by_default(tmp_path, capsys):
    """-v shows the solve, its time and the cache write, then the cache hit; without -v none of it."""
    import logging

    main(["solve", CONFIG, "--cache-dir", str(tmp_path / "quiet")])
    assert "ttr_core.pipeline" not in capsys.readouterr().err
    try:
        main(["solve", CONFIG, "--cache-dir", str(tmp_path), "-v"])
        first = capsys.readouterr().err
        main(["-v", "solve", CONFIG, "--cache-dir", str(tmp_path)])
        second = capsys.readouterr().err
    finally:
        for name in ("ttr_core", "ttr_plugins", "ttr_adapters", "ttr_experiments"):
            logging.getLogger(name).handlers = [h for h in logging.getLogger(name).handlers
                                                if not getattr(h, "_ttr_cli", False)]
            logging.getLogger(name).setLevel(logging.NOTSET)
    assert "ttr: ttr_core.pipeline: solving Isotropic on [41, 41]" in first and "solved in" in first
    assert "ttr: ttr_core.artifact.cache: cached" in first
    assert "loaded from the cache" in second and "solving" not in second
