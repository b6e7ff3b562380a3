"""The learning regression: the TTR reward must keep beating the distance reward where the
straight line to the goal leads into a dead end.

rsl-rl's PPO (a real ``OnPolicyRunner``) trains on the torch-batched car's ``trap`` layout,
128 envs, 40 iterations of 24 steps (123k env steps, about 16 s a run on one core here),
once with the TTR progress reward and once with the distance progress reward, both with
the same scale, the same seed and the same budget. What is measured is the share of the
training episodes that end at the goal over the last 10 iterations.

When this was written, the TTR run reached the goal in 0.83 of its episodes over iterations
30-40 in seeds 0 and 1 (0.92-0.97 with 256 envs in seeds 0, 1 and 2),
and the distance run stayed at 0.00 for 100 iterations (the cup's far corner is the
distance's local optimum; docs/results.md, finding 5).
"""

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("rsl_rl")

import sys  # noqa: E402
from pathlib import Path  # noqa: E402

from rsl_rl.runners import OnPolicyRunner  # noqa: E402

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402
from ttr_tasks.car_layout import BODY_RADIUS, car_ttr_config  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from rsl_rl_car import EpisodeOutcomes, train_cfg  # noqa: E402

ENVS, ITERATIONS, WINDOW, STEPS_PER_ENV = 128, 40, 10, 24
TARGET = {"target": [4.0, 4.0, 0.75], "weights": [1, 1, 1], "angle_dims": [2]}


def success_share(transform: dict, seed: int = 0) -> float:
    """Train and return the goal share of the episodes that ended in the last WINDOW iterations."""
    config = car_ttr_config("trap", (81, 81, 48), model="diff_drive", inflate=BODY_RADIUS)
    config["model"]["params"]["min_speed"] = 0.0
    config.update({"state": {"source": "obs", "key": "policy", "indices": [0, 1, 2]},
                   "goal_detection": {"source": "info", "key": "is_success"},
                   "collision_detection": {"source": "info", "key": "collision"}, "transform": transform})
    torch.manual_seed(seed)
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=ENVS, layout="trap"), seed=seed), config)
    outcomes = EpisodeOutcomes(env, STEPS_PER_ENV)
    runner_config = dict(train_cfg(STEPS_PER_ENV), save_interval=1000)
    OnPolicyRunner(env, runner_config, log_dir=None, device="cpu").learn(ITERATIONS, init_at_random_ep_len=True)
    ended, goal = sum(outcomes.ended[-WINDOW:]), sum(outcomes.goal[-WINDOW:])
    assert len(outcomes.ended) == ITERATIONS and ended > 50  # the window saw enough episodes to measure a share
    return goal / ended


def test_ttr_progress_learns_the_trap_where_distance_progress_does_not():
    """Same seed, scale and budget: the TTR reward's success share is at least 0.5 and 0.4 above the distance's."""
    torch.set_num_threads(1)
    ttr = success_share({"name": "progress", "params": {"scale": 100.0}})
    distance = success_share({"name": "distance_progress", "params": {"scale": 100.0, **TARGET}})
    assert ttr >= 0.5, f"TTR progress reached only {ttr:.2f} of its episodes' goals"
    assert ttr - distance >= 0.4, f"TTR {ttr:.2f} against distance {distance:.2f}"
