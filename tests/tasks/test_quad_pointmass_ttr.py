"""examples/quad_pointmass_ttr.yaml: a quadrotor TTR that sees (x, z) obstacles, and what it says of the slab."""

from pathlib import Path

import numpy as np
import yaml

from ttr_core.pipeline import TTRProblem

CONFIG = Path(__file__).resolve().parents[2] / "examples" / "quad_pointmass_ttr.yaml"
START = np.array([3.0, 0.0, 3.0, 0.0])  # the start area's centre, at rest: (x, v_x, z, v_z)


def solve(drop_slab=False, walls_only=False):
    config = yaml.safe_load(open(CONFIG))
    config = {k: config[k] for k in ("model", "grid", "goal", "obstacles", "solver")}
    if walls_only:
        config["obstacles"] = config["obstacles"][:4]
    elif drop_slab:
        config["obstacles"] = config["obstacles"][:-1]
    problem = TTRProblem.from_config(config)
    return problem, problem.solve()


def start_cell(problem):
    return tuple(int(np.argmin(np.abs(np.linspace(lo, hi, n) - v)))
                 for lo, hi, n, v in zip(problem.grid.lower, problem.grid.upper, problem.grid.shape, START, strict=True))


def test_the_boxes_lengthen_the_way_and_the_slab_closes_it():
    """Without the slab the start reaches the goal, later than in the empty arena (the boxes are in the way);
    with it, no path is left at the body's size (docs/results.md, finding 9)."""
    empty, phi_empty = solve(walls_only=True)
    paper, phi_paper = solve(drop_slab=True)
    blocked, phi_blocked = solve()
    free, boxes = phi_empty.values[start_cell(empty)], phi_paper.values[start_cell(paper)]
    assert np.isfinite(free) and np.isfinite(boxes) and boxes >= free
    assert np.isinf(phi_blocked.values[start_cell(blocked)])
    above_slab = blocked.grid.states()[:, 2] > 7.6
    assert np.isfinite(phi_blocked.values.ravel()[above_slab]).any()  # above the slab the goal is reachable
