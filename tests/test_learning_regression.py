"""The learning regression: the TTR reward must keep beating the distance reward where the
straight line to the goal leads into a dead end.

rsl-rl's PPO (a real ``OnPolicyRunner``) trains on the torch-batched car's ``trap`` layout,
256 envs, 40 iterations of 24 steps (246k env steps, about 20 s a run on one core here),
once with the TTR progress reward and once with the distance progress reward, both with
the same scale, the same seed and the same budget. What is measured is the share of the
training episodes that end at the goal over the last 10 iterations.

When this was written, the TTR run reached 0.92-0.97 by iteration 40 in seeds 0, 1 and 2,
and the distance run stayed at 0.00 for 100 iterations (the cup's far corner is the
distance's local optimum; docs/results.md, finding 5).
"""

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("rsl_rl")

from rsl_rl.runners import OnPolicyRunner  # noqa: E402

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl  # noqa: E402
from ttr_plugins.envs.batched_car import BatchedCarEnv  # noqa: E402
from ttr_plugins.envs.car_layout import BODY_RADIUS, car_ttr_config  # noqa: E402

ENVS, ITERATIONS, WINDOW = 256, 40, 10
TARGET = {"target": [4.0, 4.0, 0.75], "weights": [1, 1, 1], "angle_dims": [2]}


def runner_config() -> dict:
    """examples/rsl_rl_car.py's runner config (rsl-rl-lib 5.5+ keys)."""
    model = {"class_name": "MLPModel", "hidden_dims": [128, 128], "activation": "elu", "obs_normalization": True}
    return {
        "num_steps_per_env": 24, "save_interval": 1000,
        "obs_groups": {"actor": ["policy"], "critic": ["policy"]},
        "actor": {**model, "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 0.6}},
        "critic": model,
        "algorithm": {"class_name": "PPO", "learning_rate": 1e-3, "num_learning_epochs": 5, "num_mini_batches": 4,
                      "gamma": 0.99, "lam": 0.95, "entropy_coef": 0.005, "desired_kl": 0.01},
    }  # fmt: skip


def success_share(transform: dict, seed: int = 0) -> float:
    """Train and return the goal share of the episodes that ended in the last WINDOW iterations."""
    config = car_ttr_config("trap", (81, 81, 48), model="diff_drive", inflate=BODY_RADIUS)
    config["model"]["params"]["min_speed"] = 0.0
    config.update({"state": {"source": "obs", "key": "policy", "indices": [0, 1, 2]},
                   "goal_detection": {"source": "info", "key": "is_success"},
                   "collision_detection": {"source": "info", "key": "collision"}, "transform": transform})
    torch.manual_seed(seed)
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=ENVS, layout="trap"), seed=seed), config)
    counts = {"ended": 0, "goal": 0, "iteration_steps": 0}
    step = env.step

    def counting_step(actions):
        obs, rewards, dones, extras = step(actions)
        counts["iteration_steps"] += 1
        if counts["iteration_steps"] > (ITERATIONS - WINDOW) * 24:
            ended = dones.bool()
            counts["ended"] += int(ended.sum())
            counts["goal"] += int((extras["is_success"].bool() & ended).sum())
        return obs, rewards, dones, extras

    env.step = counting_step
    OnPolicyRunner(env, runner_config(), log_dir=None, device="cpu").learn(ITERATIONS, init_at_random_ep_len=True)
    assert counts["ended"] > 100  # the window saw enough episodes to measure a share
    return counts["goal"] / counts["ended"]


def test_ttr_progress_learns_the_trap_where_distance_progress_does_not():
    """Same seed, scale and budget: the TTR reward's success share is at least 0.5 and 0.4 above the distance's."""
    torch.set_num_threads(1)
    ttr = success_share({"name": "progress", "params": {"scale": 100.0}})
    distance = success_share({"name": "distance_progress", "params": {"scale": 100.0, **TARGET}})
    assert ttr >= 0.5, f"TTR progress reached only {ttr:.2f} of its episodes' goals"
    assert ttr - distance >= 0.4, f"TTR {ttr:.2f} against distance {distance:.2f}"
