"""The distance barrier of a layout, against hand-worked geometry."""

import math
import re

import pytest

from ttr_tasks.geometry import floor_box
from ttr_tasks.layout_barrier import TRAP_THRESHOLD, confirmation_layouts, distance_barrier
from ttr_tasks.layouts import RASTER, Site, generate

# start at (0, -3), goal at (0, 3): straight up
SITE = Site(((-5.0, -5.0), (5.0, 5.0)), 0.2, (-0.5, -3.5), (0.5, -2.5), (-0.5, 2.5), (0.5, 3.5))


def test_an_empty_arena_has_no_barrier():
    """Following the distance reaches the goal: no barrier, stuck in the goal itself."""
    result = distance_barrier((), SITE)
    assert result.barrier == 0.0
    assert abs(result.stuck_at[0]) <= RASTER and 2.5 <= result.stuck_at[1] <= 3.5


def test_a_wall_across_the_way_costs_the_climb_to_its_corner():
    """A wall |x| <= 2, |y| <= 0.1 (grown by the 0.2 m radius: |x| <= 2.2, |y| <= 0.3): the descent
    stops under its middle at d = 3.3 and must climb to its corner, d = hypot(2.2, 3.3)."""
    result = distance_barrier((floor_box((-2.0, -0.1), (2.0, 0.1)),), SITE)
    assert result.stuck_at[0] == pytest.approx(0.0, abs=RASTER)
    assert result.stuck_distance == pytest.approx(3.3, abs=2 * RASTER)
    assert result.barrier == pytest.approx(math.hypot(2.2, 3.3) - 3.3, abs=2 * RASTER)


def test_a_box_the_descent_slides_round_has_no_barrier():
    """A box left of the straight line: the descent touches it and slides off towards the goal."""
    assert distance_barrier((floor_box((-2.0, -0.5), (-0.1, 0.5)),), SITE).barrier == pytest.approx(0.0, abs=RASTER)


def test_a_cup_open_away_from_the_start_is_a_deeper_trap_than_a_wall():
    """A U open towards the goal side, around the start-goal line, is harder to leave than the wall alone."""
    wall = (floor_box((-2.0, -0.1), (2.0, 0.1)),)
    cup = wall + (floor_box((-2.0, -2.0), (-1.8, 0.1)), floor_box((1.8, -2.0), (2.0, 0.1)))
    assert distance_barrier(cup, SITE).barrier > distance_barrier(wall, SITE).barrier + 0.5


def test_the_confirmation_layouts_are_the_first_of_each_kind_by_seed():
    """The benchmark's confirmation tasks are what the rule picks, by seed order alone."""
    from ttr_tasks.car_layout import CAR_SITE

    chosen = confirmation_layouts()
    for seed in chosen["trap"]:
        assert distance_barrier(generate("mixed", seed, CAR_SITE).obstacles, CAR_SITE).barrier >= TRAP_THRESHOLD
    for seed in chosen["no_trap"]:
        layout = generate("mixed", seed, CAR_SITE)
        assert layout.stratum == "blocked" and distance_barrier(layout.obstacles, CAR_SITE).barrier < TRAP_THRESHOLD
    text = open("examples/experiments/benchmark.yaml").read()
    for stratum, prefix in (("trap", "trap"), ("no_trap", "notrap")):
        listed = sorted(int(s) for s in re.findall(rf"^  {prefix}(\d+): .*\n.*stratum: {stratum}\}}", text, re.M))
        assert listed == chosen[stratum]


def test_both_car_envs_report_their_layouts_barrier():
    """The env says its barrier (the experiment runner reads it, as it reads the stratum)."""
    from ttr_tasks.batched_car import BatchedCarEnv
    from ttr_tasks.car_layout import CAR_SITE, car_layout

    expected = distance_barrier(car_layout("trap").obstacles, CAR_SITE).barrier
    assert expected > 1.0  # the U-shaped dead end is a deep trap
    assert BatchedCarEnv(num_envs=1, layout="trap").distance_barrier == expected
    assert BatchedCarEnv(num_envs=1, layout="paper").distance_barrier == 0.0
    import gymnasium as gym

    import ttr_tasks  # noqa: F401 (registers the envs)

    env = gym.make("ttr_tasks:TTRCar-v0", layout="trap")
    try:
        assert env.unwrapped.distance_barrier == expected
    finally:
        env.close()


def test_the_car_page_quotes_the_named_layouts_barriers():
    """docs/tasks/car.md's figures for the named layouts are what the code gives."""
    from ttr_tasks.car_layout import CAR_SITE, car_layout

    page = " ".join(open("docs/tasks/car.md").read().split())
    trap, blocked = (distance_barrier(car_layout(name).obstacles, CAR_SITE).barrier for name in ("trap", "blocked"))
    assert f"`trap` has {trap:.1f} m and `blocked` {blocked:.1f} m" in page
    assert distance_barrier(car_layout("paper").obstacles, CAR_SITE).barrier == 0.0


@pytest.mark.parametrize("config", ["trap_replication", "trap_trpo", "trap_sac"])
def test_the_second_confirmations_layouts_are_the_first_traps_from_seed_8000(config):
    """trap_replication's tasks, and those of its repeats under TRPO and SAC, are the first 12 layouts from seed
    8000 on with a barrier of at least 0.25 m, each one evaluated in the grid."""
    chosen = confirmation_layouts(first_seed=8000, count=12)["trap"]
    text = open(f"examples/experiments/{config}.yaml").read()
    listed = [int(s) for s in re.findall(r"^  trap(\d+): .*\n.*stratum: trap\}", text, re.M)]
    assert listed == chosen
    from ttr_experiments.config import load_experiment, run_specs

    graded = {spec.task for spec in run_specs(load_experiment(f"examples/experiments/{config}.yaml")) if not spec.tuning}
    assert graded == {f"trap{seed}" for seed in chosen}
