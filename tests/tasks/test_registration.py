"""Tasks reach the registry through the ttr_register_tasks hook, and gymnasium through register_tasks:
a third-party task package's env is made by its id alone, as a built-in one is."""

from __future__ import annotations

import zlib

import gymnasium as gym
import numpy as np
import pytest

from tests.core.plugins.test_registry import make_distribution
from ttr_core.errors import ConfigError, PluginLoadError, PluginWarning
from ttr_core.plugins.loading import get_plugin_manager
from ttr_core.plugins.registry import Registry, clear_registry_cache, get_registry
from ttr_core.plugins.task import Task
from ttr_tasks import find_task, make_batched, register_tasks

TASK_PACKAGE = '''
import gymnasium as gym
import numpy as np
from ttr_core import hookimpl
from ttr_core.plugins.task import Task


class LineEnv(gym.Env):
    observation_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float64)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float64)

    def __init__(self, start=0.5):
        self.start = start

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        self.x = np.array([self.start])
        return self.x.copy(), {}

    def step(self, action):
        self.x = np.clip(self.x + 0.1 * np.asarray(action, float), -1.0, 1.0)
        return self.x.copy(), 0.0, bool(abs(self.x[0]) < 0.05), False, {}


@hookimpl
def ttr_register_tasks():
    return {"ThirdPartyLine-v0": Task(f"{__name__}:LineEnv", max_episode_steps=7, kwargs={"start": 0.25})}
'''


@pytest.fixture
def task_package(tmp_path, monkeypatch):
    site = tmp_path / "site"
    site.mkdir()
    make_distribution(site, "ttr_line_tasks", TASK_PACKAGE, dist="ttr-line-tasks")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("TTR_DISABLE_PLUGIN_AUTOLOAD", raising=False)
    clear_registry_cache()
    yield site
    clear_registry_cache()
    gym.registry.pop("ThirdPartyLine-v0", None)


def test_the_built_in_tasks_come_through_the_hook():
    """The built-ins are the ttr_tasks plugin's records, one of them batched, and gymnasium knows them."""
    tasks = get_registry().tasks
    assert {"TTRPoint-v0", "TTRCar-v0", "TTRPlanarQuad-v0", "batched_car"} <= set(tasks)
    assert get_registry().entries["task"]["TTRCar-v0"].plugin == "ttr_tasks"
    assert tasks["batched_car"].batched and not tasks["TTRCar-v0"].batched
    register_tasks()
    assert gym.spec("TTRPoint-v0").max_episode_steps == 60
    assert find_task("ttr_tasks:TTRPoint-v0") is tasks["TTRPoint-v0"] and find_task("CartPole-v1") is None


def test_a_third_party_task_is_made_by_its_id_alone(task_package):
    """After installing a task package, gym.make and a wrapped config find its env, kwargs and time limit."""
    from ttr_adapters.config import EnvSpec
    from ttr_adapters.gymnasium import make_env_from_spec

    assert get_registry().task("ThirdPartyLine-v0").kwargs == {"start": 0.25}
    register_tasks()
    env = gym.make("ThirdPartyLine-v0")
    obs, _ = env.reset(seed=0)
    assert obs[0] == 0.25 and env.spec.max_episode_steps == 7
    made = make_env_from_spec(EnvSpec(id="ThirdPartyLine-v0", kwargs={"start": -1.0}))
    assert made.reset(seed=0)[0][0] == -1.0
    steps = 0
    truncated = terminated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = made.step(np.array([1.0]))
        steps += 1
    assert steps == 7 and truncated  # the registered time limit


def test_the_batched_task_is_made_with_its_defaults():
    env = make_batched("batched_car", 3)
    assert env.num_envs == 3 and "float64" in str(env.dtype)  # the task's default kwargs
    with pytest.raises(ConfigError, match=r"'TTRCar-v0' is not a batched task; the batched tasks are \['batched_car'\]"):
        make_batched("TTRCar-v0", 3)


@pytest.mark.parametrize("body, message", [
    ('return {"not an id!": Task("m:C")}', "is not an env id"),
    ('return {"Odd-v0": "m:C"}', "is not a ttr_core.plugins.task.Task"),
])  # fmt: skip
def test_a_bad_task_record_is_skipped_naming_the_plugin(task_package, monkeypatch, body, message):
    module = f"ttr_odd_tasks_{zlib.crc32(body.encode())}"  # a fresh module: sys.modules keeps the last one
    make_distribution(task_package, module,
                      "from ttr_core import hookimpl\nfrom ttr_core.plugins.task import Task\n@hookimpl\n"
                      f"def ttr_register_tasks():\n    {body}\n", dist=f"ttr-odd-tasks-{zlib.crc32(body.encode())}")
    with pytest.warns(PluginWarning, match=message):
        registry = Registry(get_plugin_manager())
    assert "TTRCar-v0" in registry.tasks
    monkeypatch.setenv("TTR_STRICT_PLUGINS", "1")
    with pytest.raises(PluginLoadError, match=module):
        Registry(get_plugin_manager())


@pytest.mark.parametrize("kwargs, message", [
    ({}, "needs an entry_point or a vector_entry_point"),
    ({"entry_point": "no_colon"}, "is not 'module:Class'"),
    ({"vector_entry_point": "pkg.mod:Class extra"}, "is not 'module:Class'"),
])
def test_a_task_record_must_name_its_env(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        Task(**kwargs)
