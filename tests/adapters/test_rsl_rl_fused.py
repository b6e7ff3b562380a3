"""The compiled rsl-rl step (ttr_adapters.rsl_rl_fused) against the general torch path, on the real batched car."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("rsl_rl")

from ttr_adapters.rsl_rl import RslRlTTRReward, TensorEnvToRslRl  # noqa: E402
from ttr_plugins.transforms.fused import FusedVecReward  # noqa: E402
from ttr_tasks.batched_car import BatchedCarEnv  # noqa: E402

from .fused_cases import CAR_CONFIG, TRANSFORMS, car_config  # noqa: E402

CONFIG = CAR_CONFIG
_config = car_config


def _pair(config, n=32, env_type=TensorEnvToRslRl, **kwargs):
    """The same env twice, wrapped: the compiled step, and the general path (the compiled stepper removed)."""
    fused = RslRlTTRReward(env_type(BatchedCarEnv(num_envs=n, max_episode_steps=12), seed=3), config, **kwargs)
    general = RslRlTTRReward(env_type(BatchedCarEnv(num_envs=n, max_episode_steps=12), seed=3), config,
                             ttr=fused.reward_fn.ttr if config.get("goal_conditioned") is None else None, **kwargs)
    general._fused = None
    return fused, general


def _run_both(fused, general, steps=30):
    """Step both with the same random actions; every reward, phi and log must agree."""
    assert fused._fused is not None, "the compiled step does not apply to this config"
    generator = torch.Generator().manual_seed(0)
    logged = 0
    for _ in range(steps):
        actions = torch.rand((fused.num_envs, 2), generator=generator) * 2 - 1
        _, r_fused, d_fused, x_fused = fused.step(actions.clone())
        _, r_general, d_general, x_general = general.step(actions.clone())
        torch.testing.assert_close(d_fused, d_general)
        torch.testing.assert_close(r_fused, r_general.to(r_fused.dtype), rtol=1e-5, atol=1e-3)
        torch.testing.assert_close(x_fused["ttr"], x_general["ttr"].to(torch.float32), rtol=1e-5, atol=1e-4)
        logs_fused, logs_general = x_fused.get("log", {}), x_general.get("log", {})
        keys = sorted(k for k in logs_general if k.startswith("/ttr/"))
        assert sorted(k for k in logs_fused if k.startswith("/ttr/")) == keys
        for key in keys:
            torch.testing.assert_close(logs_fused[key], logs_general[key].to(torch.float32), rtol=1e-4, atol=1e-2)
        logged += len(keys) > 0
    assert logged > 0, "no episode ended in the rollout: the episode logs were not compared"


@pytest.mark.parametrize("transform", sorted(TRANSFORMS))
def test_every_builtin_transform_gives_the_general_paths_rewards_phi_and_logs(transform):
    """Over 30 random steps of 32 cars (episodes of 12 steps, collisions), the compiled step's rewards,
    extras['ttr'] and episode sums equal the torch path's, for each built-in transform."""
    _run_both(*_pair(_config(transform)))


def test_terminal_state_from_extras_and_goal_from_termination():
    """state from extras['terminal_state'] (no reset state known: the next step has no previous one) and a goal
    flag read from termination, with collisions from extras."""
    config = _config("progress", state={"source": "info", "key": "terminal_state"},
                     goal_detection={"source": "terminated"})
    _run_both(*_pair(config))


class _NoFinal(TensorEnvToRslRl):
    def step(self, actions):
        obs, rewards, dones, extras = super().step(actions)
        extras.pop("final_obs")
        extras.pop("terminal_state", None)
        return obs, rewards, dones, extras


def test_missing_terminal_previous_reads_the_state_before_the_step():
    """missing_terminal='previous': both paths read the state before the last step for an ended episode."""
    _run_both(*_pair(_config("distance_progress"), env_type=_NoFinal, missing_terminal="previous"))


def test_a_nan_state_takes_the_general_path_and_its_error():
    """A NaN state stops the kernel before it writes (it returns -1); the general path then raises, naming it."""
    from ttr_adapters.nan_policy import RuntimeStateError

    fused, _ = _pair(_config("progress"), n=4)
    fused.env.env.state[2, 0] = float("nan")
    with pytest.raises(RuntimeStateError, match="env 2"):
        fused.step(torch.zeros(4, 2))


def test_the_compiled_step_applies_only_where_it_can_run():
    """Sets as flag sources, state.nan: warn and a CPU-only kernel: the general path is kept, with the same rewards."""
    assert isinstance(RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=2)), CONFIG)._fused.fused,
                      FusedVecReward)
    by_sets = _config("progress", goal_detection={"source": "ttr_goal"})
    assert RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=2)), by_sets)._fused is None
    warn = _config("progress", state={"source": "obs", "key": "policy", "indices": [0, 1, 2], "nan": "warn"})
    assert RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=2)), warn)._fused is None


def test_the_previous_state_buffers_never_alias_the_envs_observation():
    """The kernel writes the previous states in place: into a buffer of its own, never the env's observation."""
    env = RslRlTTRReward(TensorEnvToRslRl(BatchedCarEnv(num_envs=8)), CONFIG)
    for _ in range(3):
        obs, *_ = env.step(torch.ones(8, 2))
        assert not np.shares_memory(env._prev_states.numpy(), obs["policy"].numpy())


@pytest.mark.parametrize("dims", [2, 4])
def test_the_kernels_lookup_serves_2_and_4_dimensional_ttrs(dims):
    """The compiled call looks phi up with the unrolled kernel of the TTR's dimension: a 2-D isotropic TTR on the
    car's (x, y), and a 4-D one on (x, y, theta, v), give the general path's rewards, phi and logs."""
    lower, upper = [-5.0] * dims, [5.0] * dims
    lower[2:], upper[2:] = [-3.5, -0.5][: dims - 2], [3.5, 1.5][: dims - 2]
    config = _config("progress", state={"source": "obs", "key": "policy", "indices": list(range(dims))})
    config.update(model={"name": "isotropic", "params": {"dim": dims, "max_speed": 1.0}},
                  grid={"lower": lower, "upper": upper, "shape": [13] * dims},
                  goal={"type": "ball", "center": [4.0, 4.0, 0.0, 0.5][:dims], "radius": 1.2},
                  obstacles=None, solver={"name": "lax_friedrichs"})  # an isotropic model's fastest solve
    fused, general = _pair(config, n=24)
    assert fused._fused.fused.ttr.grid.ndim == dims
    _run_both(fused, general)


def test_states_beyond_the_grid_warn_once_on_the_compiled_path():
    """A grid narrower than the arena: the kernel counts the states beyond it, the wrapper names one of them in a
    single OutsideGridWarning (not one per step), and the rewards still equal the general path's."""
    from ttr_adapters.grid_watch import OutsideGridWarning

    config = _config("progress")
    config["grid"] = {"lower": [-2.0, -2.0, "-pi"], "upper": [5.0, 5.0, "pi"], "shape": [36, 36, 24],
                      "periodic": [2]}
    config["obstacles"] = [o for o in config["obstacles"] if o["lower"][0] > -6.0 and o["upper"][0] < 6.0]
    fused, general = _pair(config, n=16)
    assert fused._fused is not None
    with pytest.warns(OutsideGridWarning, match=r"beyond the TTR grid: (x|y) \(dimension [01]\)") as caught:
        _run_both(fused, general, steps=12)
    assert sum(w.category is OutsideGridWarning for w in caught) == 2  # one per wrapper: fused and general
    assert fused.reward_fn.grid_watch.warned and fused._fused.fused.beyond > 0
