"""Config values that `ttr solve` rejects are rejected by `ttr check` too, each with one line naming the
field (issue 30, classes 3, 9, 10, 13 and 14): no traceback, no hang, nothing accepted that fails later."""

import copy
import re
import time

import pytest

from ttr_core.cli.main import main

BASE = {
    "model": {"name": "isotropic", "params": {"dim": 2}},
    "grid": {"lower": [-1, -1], "upper": [1, 1], "shape": [11, 11]},
    "goal": {"type": "ball", "center": [0, 0], "radius": 0.25},
}


def lax(**settings):
    return {"solver": {"name": "lax_friedrichs", "settings": settings}}


CASES = {  # name -> (changes to BASE, the field the error names, a phrase of it)
    "unknown setting": (lax(tolx=1e-3), "solver.settings", "has no setting 'tolx'"),
    "tol: small": (lax(tol="small"), "solver.settings.tol", "valid number"),
    "tol: 0": (lax(tol=0), "solver.settings.tol", "tol must be positive"),
    "tol: 10**-400 (0, not 'too large')": (lax(tol="10**-400"), "solver.settings.tol", "tol must be positive"),
    "max_sweeps: 2.5": (lax(max_sweeps=2.5), "solver.settings.max_sweeps", "valid integer"),
    "control_samples: 1": ({"solver": {"name": "semi_lagrangian", "settings": {"control_samples": 1}}},
                           "solver.settings.control_samples", "at least 2"),
    "control_samples: 100000": ({"solver": {"name": "value_iteration", "settings": {"control_samples": 100000}}},
                                "solver.settings.control_samples", "control samples, over 1,000,000"),
    "isotropic dim 12 on 3^12 (11^12 controls)": (
        {"model": {"name": "isotropic", "params": {"dim": 12}},
         "grid": {"lower": [-1] * 12, "upper": [1] * 12, "shape": [3] * 12},
         "goal": {"type": "ball", "center": [0] * 12, "radius": 0.5}},
        "solver.settings.control_samples", "11**12"),
    "isotropic dim 1e8 (hung)": ({"model": {"name": "isotropic", "params": {"dim": 100000000}}},
                                 "model.params.dim", "between 1 and 16"),
    "bounds +-1.5e308": ({"grid": {"lower": [-1.5e308, -1], "upper": [1.5e308, 1], "shape": [11, 11]}},
                         "grid", "wider than a float can hold"),
    "goal dims [0, 0]": ({"goal": {"type": "ball", "center": [0, 0], "radius": 0.25, "dims": [0, 0]}},
                         "goal.ball.dims", "distinct state axes"),
    "goal dims [-3, -2]": ({"goal": {"type": "ball", "center": [0, 0], "radius": 0.25, "dims": [-3, -2]}},
                           "goal.ball.dims", "no negative"),
    "empty occupancy map": ({"obstacles": [{"type": "occupancy", "map": []}]}, "obstacles.0.occupancy",
                            "map is empty"),
    "ragged occupancy map": ({"obstacles": [{"type": "occupancy", "map": [[0, 1], [1]]}]}, "obstacles.0.occupancy",
                             "ragged: row 0 has 2 cells, row 1 1"),
}


@pytest.mark.parametrize("name", CASES)
def test_ttr_check_refuses_what_solve_would_with_one_line(tmp_path, capsys, name):
    """Exit 2, one `ttr: error:` line (or the config's field list) naming the field, within seconds."""
    import yaml

    changes, field, phrase = CASES[name]
    config = copy.deepcopy(BASE)
    config.update(changes)
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(config))
    started = time.perf_counter()
    code = main(["check", str(path)])
    out, err = capsys.readouterr()
    assert code == 2, out
    assert err.startswith("ttr: error:") and "Traceback" not in err
    assert field in err and phrase in err, err
    assert time.perf_counter() - started < 10.0


def test_a_valid_config_still_checks(tmp_path, capsys):
    """The control-sample and settings checks pass an ordinary config."""
    import yaml

    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump({**BASE, **lax(tol=1e-4, max_sweeps=50)}))
    assert main(["check", str(path)]) == 0
    assert "valid" in capsys.readouterr().out


def test_final_values_are_never_negative():
    """A free cell that a solver's last sweep left below 0 reads 0; goal 0, obstacles and never-reached inf."""
    import numpy as np

    from ttr_core.problem.cells import BIG, FREE, GOAL, OBSTACLE, final_values

    phi = np.array([-0.0053, 0.0, 2.5, BIG, 1.0])
    status = np.array([FREE, GOAL, FREE, FREE, OBSTACLE], dtype=np.int8)
    assert final_values(phi, status).tolist() == [0.0, 0.0, 2.5, np.inf, np.inf]


def test_a_model_infinite_at_grid_nodes_is_refused(tmp_path, capsys):
    """CasADi f = cos(theta) / (x - 1) is infinite on the x = 1 nodes of the grid: refused by ttr check,
    naming the model (before, the check sampled 67 random states and missed it)."""
    import yaml

    data = yaml.safe_load(open("examples/casadi_dubins.yaml"))
    data["model"]["params"]["f"] = ["v*cos(theta)/(x - 1)", "v*sin(theta)", "omega"]
    path = tmp_path / "pole.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "model: f(s, a) of model 'casadi' is not finite at the state [1.0," in err


VI_PEAK = """
import re, sys, warnings, yaml, torch
torch.set_num_threads(1)
from ttr_core.pipeline import TTRProblem


def status_kb(name):  # this process's own memory (ru_maxrss would start at the forking parent's size)
    return int(re.search(name + r":\\s+(\\d+) kB", open("/proc/self/status").read()).group(1))


config = yaml.safe_load(open("examples/dubins.yaml"))
config["grid"]["shape"] = [61, 61, 32]
config["solver"] = {"name": "value_iteration", "settings": {"max_iterations": 3}}
problem = TTRProblem.from_config(config)
before = status_kb("VmRSS")
warnings.simplefilter("ignore")
problem.solve()
print(problem.size().bytes, (status_kb("VmHWM") - before) * 1024)
"""


@pytest.mark.slow
def test_the_value_iteration_estimate_covers_its_measured_peak():
    """value_iteration's own estimate (stencils and samples) is at least the peak memory growth of a real
    solve and at most twice it (before: the generic bound, 6x too low). On 61 x 61 x 32 cells: on 41 x 41 x 32
    the growth the estimate does not count (allocator pools, about 10-30 MB from run to run) took the peak
    above the estimate in one run of two (119 MB against 111 MB)."""
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-c", VI_PEAK], capture_output=True, text=True, timeout=300)
    estimate, peak = (int(v) for v in run.stdout.split())
    assert peak <= estimate <= 2 * peak, (estimate, peak)


def test_the_value_iteration_estimate_refuses_the_probes_solve(tmp_path, capsys, monkeypatch):
    """A 0.25 GB limit refuses the probe's 121 x 121 x 48 value_iteration solve in `ttr check` (it peaked
    at 1.4 GB under the generic estimate of 202 MB)."""
    import yaml

    config = yaml.safe_load(open("examples/dubins.yaml"))
    config["grid"]["shape"], config["solver"] = [121, 121, 48], {"name": "value_iteration"}
    path = tmp_path / "vi.yaml"
    path.write_text(yaml.safe_dump(config))
    monkeypatch.setenv("TTR_MAX_SOLVE_GB", "0.25")
    assert main(["check", str(path)]) == 2
    needed = float(re.search(r"needs about ([0-9.]+) GB", capsys.readouterr().err).group(1))
    assert needed >= 1.4  # at least the measured peak


@pytest.mark.parametrize(("change", "message"), [
    ({"f": ["v*cos(theta)", "v*sin(theta)", "omega + 1/0"]}, "divides by zero"),
    ({"f": ["v*cos(theta)", "v*sin(theta)", "omega * 9**9**9"]}, "too large a number"),
    ({"f": ["v*cos(theta)", "v*sin(theta)", "omega * 2.0**10000"]}, "too large a number"),
    ({"f": ["v*cos(theta)" + " + x" * 20000, "v*sin(theta)", "omega"]}, "characters long; at most 2,000"),
    ({"control_points_per_dim": 0}, "control_points_per_dim: 0 must be between 2"),
    ({"control_points_per_dim": 100000}, "control_points_per_dim: 100000 must be between 2"),
])
def test_casadi_expressions_and_sampling_are_one_line_errors(tmp_path, capsys, change, message):
    """CasADi strings: 1/0, 9**9**9, 2.0**10000, a 20,000-term expression and a control sample of 0 or
    100,000 points per control were tracebacks or a MemoryError after 42 s; now one line each."""
    import yaml

    data = yaml.safe_load(open("examples/casadi_dubins.yaml"))
    data["model"]["params"].update(change)
    path = tmp_path / "casadi.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ttr: error:") and message in err and len(err.strip().splitlines()) == 1
