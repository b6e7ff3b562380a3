"""GPU checks (marked ``gpu``): they run where a CUDA device is, and are skipped with a note elsewhere (CI has none).

On a GPU machine: ``pytest -m gpu tests/gpu``. They compare the device paths with the CPU ones
that the rest of the suite checks against closed forms.
"""

import numpy as np
import pytest

torch = pytest.importorskip("torch")

pytestmark = [pytest.mark.gpu, pytest.mark.skipif(not torch.cuda.is_available(),
                                                  reason="no CUDA device here: the GPU checks run on a GPU machine")]


def test_torch_interpolation_on_the_device_equals_the_numpy_kernel():
    from ttr_core.pipeline import TTRProblem

    ttr = TTRProblem.from_config("examples/car_rsl_rl.yaml").solve_cached()[0]
    rng = np.random.default_rng(0)
    states = np.column_stack([rng.uniform(-5.5, 5.5, 100_000), rng.uniform(-5.5, 5.5, 100_000),
                              rng.uniform(-7, 7, 100_000)])
    cpu = ttr.evaluate(states)[0]
    gpu = ttr.evaluate(torch.as_tensor(states, device="cuda"))[0].cpu().numpy()
    np.testing.assert_allclose(gpu, cpu, rtol=1e-9, atol=1e-9)


def test_the_batched_reward_on_the_device_equals_numpys_and_the_rsl_rl_wrapper_runs_there():
    from ttr_adapters.batch import TTRRewardFunction
    from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl
    from ttr_tasks.batched_car import BatchedCarEnv

    fn = TTRRewardFunction("examples/car_rsl_rl.yaml")
    rng = np.random.default_rng(1)
    states, prev = (np.column_stack([rng.uniform(-5, 5, 4096), rng.uniform(-5, 5, 4096), rng.uniform(-3, 3, 4096)])
                    for _ in range(2))
    flags = {name: rng.random(4096) < 0.05 for name in ("terminated", "reached_goal", "collided")}
    args = {"env_reward": np.zeros(4096), "prev_states": prev, "prev_ttr": fn.ttr.evaluate(prev)[0],
            "valid_prev": np.ones(4096, bool), **flags}
    on_cpu = fn(states, **args).reward
    cuda = {k: torch.as_tensor(v, device="cuda") for k, v in args.items()}
    on_gpu = fn(torch.as_tensor(states, device="cuda"), **cuda).reward.cpu().numpy()
    np.testing.assert_allclose(on_gpu, on_cpu, rtol=1e-9, atol=1e-9)
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=4096, device="cuda"), seed=0),
                         "examples/car_rsl_rl.yaml")
    assert env._fused is None  # the torch path on the device
    for _ in range(20):
        _, rewards, _, extras = env.step(torch.rand((4096, 2), device="cuda") * 2 - 1)
    assert rewards.device.type == "cuda" and torch.isfinite(rewards).all()
