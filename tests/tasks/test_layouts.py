"""Car layouts as data: generated and user layouts, checked against the TTR the solver computes."""

import numpy as np
import pytest
import yaml

from ttr_core.errors import ConfigError
from ttr_core.pipeline import TTRProblem
from ttr_tasks.car_layout import (
    BODY_RADIUS,
    CAR_SITE,
    START_LOWER,
    START_UPPER,
    car_layout,
    car_ttr_config,
)
from ttr_tasks.geometry import floor_box as box
from ttr_tasks.layouts import GENERATORS, layout_problem

SEEDS = range(12)


def start_area_phi(layout, shape=(61, 61, 24)):
    """phi of the differential-drive TTR (obstacles grown by the robot's radius) over the start area's grid points."""
    config = car_ttr_config(layout, shape, model="diff_drive", inflate=BODY_RADIUS)
    config["model"]["params"]["min_speed"] = 0.0
    problem = TTRProblem.from_config(config)
    phi = problem.solve()
    states = problem.grid.states()
    inside = ((states[:, 0] >= START_LOWER[0]) & (states[:, 0] <= START_UPPER[0])
              & (states[:, 1] >= START_LOWER[1]) & (states[:, 1] <= START_UPPER[1]))
    return phi.values.ravel()[inside]


def test_named_layouts_keep_their_boxes_and_get_their_strata():
    assert {name: car_layout(name).stratum for name in ("paper", "blocked", "trap")} == {
        "paper": "open", "blocked": "blocked", "trap": "blocked"}


@pytest.mark.parametrize("generator", [*sorted(GENERATORS), "mixed"])
def test_a_seed_always_gives_the_same_usable_layout(generator):
    layouts = [car_layout({"generator": generator, "seed": seed}) for seed in SEEDS]
    again = [car_layout({"generator": generator, "seed": seed}) for seed in SEEDS]
    assert [a.obstacles for a in layouts] == [b.obstacles for b in again]
    assert len({a.obstacles for a in layouts}) == len(layouts)  # every seed a different layout
    assert all(layout_problem(a.obstacles, CAR_SITE) is None and a.obstacles for a in layouts)


def test_generated_layouts_cover_both_strata():
    strata = [car_layout({"generator": g, "seed": s}).stratum for g in ("boxes", "cup", "mixed") for s in range(24)]
    assert strata.count("open") >= 10 and strata.count("blocked") >= 10
    assert {car_layout({"generator": g, "seed": 0}).stratum for g in ("corridor", "maze")} == {"blocked"}


@pytest.mark.parametrize("spec", [{"generator": "cup", "seed": 3}, {"generator": "maze", "seed": 1},
                                  {"generator": "corridor", "seed": 2}])
def test_a_generated_layout_has_a_finite_ttr_from_the_whole_start_area(spec):
    """The guarantee, checked with the real PDE: phi is finite at every start-area grid point."""
    phi = start_area_phi(spec)
    assert len(phi) > 20 and np.isfinite(phi).all()


def test_the_way_through_check_agrees_with_the_solver():
    """A wall across the arena with a gap narrower than the robot: refused, and its TTR is infinite at the start."""
    gap = 1.5 * BODY_RADIUS  # a disk of radius BODY_RADIUS needs 2 BODY_RADIUS
    boxes = [{"lower": [-5.0, 0.0], "upper": [-gap / 2, 0.3]}, {"lower": [gap / 2, 0.0], "upper": [5.0, 0.3]}]
    with pytest.raises(ConfigError, match=r"layout\.boxes\[1\].*cannot drive") as caught:
        car_layout(boxes)
    assert caught.value.field == "layout.boxes[1]"
    closed = tuple(box(b["lower"], b["upper"]) for b in boxes)
    assert np.isinf(start_area_phi_of(closed)).all()
    wide = [{"lower": [-5.0, 0.0], "upper": [-0.6, 0.3]}, {"lower": [0.6, 0.0], "upper": [5.0, 0.3]}]
    assert car_layout(wide).stratum == "blocked" and np.isfinite(start_area_phi(wide)).all()


def start_area_phi_of(obstacles):
    """start_area_phi for boxes that the layout check would refuse (bypassing it, to ask the solver)."""
    config = car_ttr_config("paper", (61, 61, 24), model="diff_drive", inflate=BODY_RADIUS)
    config["model"]["params"]["min_speed"] = 0.0
    config["obstacles"] = [o for o in config["obstacles"] if o["lower"][0] < -5.0 or o["upper"][0] > 5.0
                           or o["lower"][1] < -5.0 or o["upper"][1] > 5.0]  # the arena's walls only
    for b in obstacles:
        lower, upper = b.bounds((0, 1), BODY_RADIUS)
        config["obstacles"].append({"type": "box", "lower": lower, "upper": upper, "dims": [0, 1]})
    problem = TTRProblem.from_config(config)
    states = problem.grid.states()
    inside = ((states[:, 0] >= START_LOWER[0]) & (states[:, 0] <= START_UPPER[0])
              & (states[:, 1] >= START_LOWER[1]) & (states[:, 1] <= START_UPPER[1]))
    return problem.solve().values.ravel()[inside]


@pytest.mark.parametrize(("boxes", "field", "match"), [
    ([{"lower": [-0.5, -3.8], "upper": [0.5, -3.2]}], "layout.boxes[0]", "covers the start area"),
    ([{"lower": [0, 0], "upper": [1, 1]}, {"lower": [3.9, 3.9], "upper": [4.6, 4.6]}], "layout.boxes[1]",
     "covers the goal"),
    ([{"lower": [0, 0]}], "layout.boxes[0]", "exactly 'lower"),
    ([{"lower": [1, 1], "upper": [0, 2]}], "layout.boxes[0]", "must be below"),
    ([{"lower": [0, "a"], "upper": [1, 1]}], "layout.boxes[0]", "two numbers"),
    ([{"lower": [6, 6], "upper": [7, 7]}], "layout.boxes[0]", "outside the arena"),
    ([{"lower": [0, 0], "upper": [1, float("nan")]}], "layout.boxes[0]", "finite"),
])
def test_a_bad_user_layout_is_one_error_naming_the_box(boxes, field, match):
    with pytest.raises(ConfigError, match=match) as caught:
        car_layout({"boxes": boxes})
    assert caught.value.field == field
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize(("spec", "match"), [
    ("nowhere", "not a car layout"), ({"generator": "spiral", "seed": 0}, "not a layout generator"),
    ({"generator": "cup", "seed": -1}, "non-negative integer"), ({"generator": "cup"}, "give a name"),
    ({"boxes": "x"}, "a list of"),
])
def test_a_bad_layout_spec_says_how_to_fix_it(spec, match):
    with pytest.raises(ConfigError, match=match):
        car_layout(spec)


def test_batched_car_takes_a_layout_from_yaml_and_collides_with_its_boxes():
    torch = pytest.importorskip("torch")
    from ttr_tasks.batched_car import BatchedCarEnv

    spec = yaml.safe_load("""
    boxes:
      - {lower: [-1.0, -1.0], upper: [1.0, 1.0]}
      - {lower: [2.0, 2.0], upper: [3.0, 2.5]}
    """)
    env = BatchedCarEnv(num_envs=2, layout=spec, dtype="float64")
    assert env.stratum == "blocked" and env.boxes.shape == (2, 4)
    env.reset_tensors(seed=0)
    env.state[:, :3] = torch.tensor([[0.0, -1.3, np.pi / 2], [0.0, -3.0, -np.pi / 2]], dtype=env.state.dtype)
    env.state[:, 3:] = 0.0
    collided = torch.zeros(2, dtype=torch.bool)
    for _ in range(10):
        _, _, _, _, info = env.step_tensors(torch.tensor([[1.0, 0.0], [0.0, 0.0]], dtype=env.state.dtype))
        collided |= info["collision"]
    assert collided.tolist() == [True, False]  # the first drives into the box, the second stands still
    assert env.ttr_config()["obstacles"][0]["lower"] == [-1.0 - BODY_RADIUS - 0.05, -1.0 - BODY_RADIUS - 0.05]


def test_pybullet_car_builds_a_generated_layout():
    pytest.importorskip("pybullet")
    import gymnasium as gym

    import ttr_tasks  # noqa: F401

    spec = {"generator": "cup", "seed": 4}
    env = gym.make("ttr_tasks:TTRCar-v0", layout=spec)
    try:
        env.reset(seed=0)
        base = env.unwrapped
        assert base.obstacles == car_layout(spec).obstacles and base.stratum == car_layout(spec).stratum
        env.step(env.action_space.sample())
    finally:
        env.close()


@pytest.mark.parametrize(("experiment", "first_seed", "count"), [("benchmark", 1000, 12), ("goal_tied", 7000, 6)])
def test_experiment_layouts_are_the_first_of_each_stratum_by_seed(experiment, first_seed, count):
    """An experiment's open and blocked tasks are what stratified_layouts picks by seed order alone, each task named
    for its stratum, and each layout of the stratum it is filed under."""
    import re

    from ttr_tasks.car_layout import CAR_SITE
    from ttr_tasks.layouts import generate, stratified_layouts

    chosen = stratified_layouts("mixed", first_seed, count, CAR_SITE)
    text = open(f"examples/experiments/{experiment}.yaml").read()
    for stratum, seeds in chosen.items():
        listed = sorted(int(s) for s in re.findall(rf"^  {stratum}(\d+): .*seed: (?:\d+)", text, re.M))
        assert listed == seeds
        assert all(generate("mixed", seed, CAR_SITE).stratum == stratum for seed in seeds)
    first_open, first_blocked = chosen["open"][0], chosen["blocked"][0]
    assert min(first_open, first_blocked) == first_seed  # nothing before the first seed, nothing skipped at the start
