"""Wrapped envs work in forked workers after the parent stepped them (no thread pool was started).

Each check runs in a subprocess: a worker that dies takes only that process down.
"""

import subprocess
import sys
import textwrap

import pytest

ASYNC = textwrap.dedent("""
    import gymnasium as gym, ttr_adapters, ttr_tasks
    env = ttr_adapters.make("examples/point_ttr.yaml")
    env.reset(seed=0); env.step(env.action_space.sample())
    envs = gym.vector.AsyncVectorEnv([lambda: ttr_adapters.make("examples/point_ttr.yaml")] * 2, context="fork")
    envs.reset(seed=0)
    for _ in range(5):
        _, rewards, *_ = envs.step(envs.action_space.sample())
    assert len(rewards) == 2 and all(r == r for r in rewards), rewards
    envs.close()
    print("ok")
""")

SUBPROC = textwrap.dedent("""
    import gymnasium as gym, numpy as np, ttr_adapters, ttr_tasks
    from stable_baselines3.common.vec_env import SubprocVecEnv
    env = ttr_adapters.make("examples/point_ttr.yaml")
    env.reset(seed=0); env.step(env.action_space.sample())
    if __name__ == "__main__":
        venv = SubprocVecEnv([lambda: ttr_adapters.make("examples/point_ttr.yaml")] * 2, start_method="fork")
        venv.reset()
        for _ in range(5):
            _, rewards, _, infos = venv.step(np.zeros((2, 2), dtype=np.float32))
        assert all("ttr" in info for info in infos)
        venv.close()
        print("ok")
""")


@pytest.mark.parametrize("script", [ASYNC, SUBPROC], ids=["AsyncVectorEnv", "SubprocVecEnv"])
def test_forked_workers_after_the_parent_used_the_env(script, tmp_path):
    """Forked gymnasium and SB3 workers step wrapped envs after the parent stepped one (once: EOFError)."""
    if "stable_baselines3" in script:
        pytest.importorskip("stable_baselines3")
    path = tmp_path / "run.py"
    path.write_text(script)
    result = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0 and result.stdout.strip().endswith("ok"), result.stderr[-2000:]
