"""The one state reader: a class per StateSpec.source, whose one-env reader equals its general read."""

from __future__ import annotations

import typing
from types import SimpleNamespace

import numpy as np
import pytest

from ttr_adapters.config import StateSpec
from ttr_adapters.extract import StateExtractor
from ttr_adapters.state_sources import SOURCES

OBS = np.array([0.5, -1.25, 2.0, 3.5], dtype=np.float32)
ENV = SimpleNamespace(unwrapped=SimpleNamespace(pose=np.array([0.5, 2.0])))


def pose(env, obs, info):
    return [obs[0], obs[2]]


SPECS = {
    "obs": {"source": "obs", "indices": [0, 2]},
    "info": {"source": "info", "key": "pose"},
    "attr": {"source": "attr", "path": "pose"},
    "callable": {"source": "callable", "fn": f"{__name__}:pose"},
    "expression": {"source": "expression", "define": {"x": "obs[0]"}, "components": ["x", "obs[2]"]},
}


def test_every_state_source_has_one_class():
    assert set(SOURCES) == set(typing.get_args(StateSpec.model_fields["source"].annotation)) == set(SPECS)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_the_one_env_reader_equals_the_general_read(name):
    """The single-env fast path gives the same float64 state as the general path, as a new array."""
    extractor = StateExtractor(StateSpec(**SPECS[name]), 2)
    info = {"pose": [0.5, 2.0]}
    general = extractor(ENV, OBS, info)
    fast = extractor.reader()(ENV, OBS, info)
    np.testing.assert_array_equal(general, [0.5, 2.0])
    np.testing.assert_array_equal(fast, general)
    assert fast.dtype == np.float64 and not np.shares_memory(fast, OBS)
    batched = extractor(ENV, np.stack([OBS, OBS]), {"pose": np.array([[0.5, 2.0]] * 2)}, batched=True) \
        if name not in ("attr", "callable") else None
    if batched is not None:
        np.testing.assert_array_equal(batched, [[0.5, 2.0]] * 2)


def test_tensor_envs_read_an_observation_group_or_an_extras_key():
    torch = pytest.importorskip("torch")
    obs = {"policy": torch.tensor(np.stack([OBS, 2 * OBS]))}
    scattered = StateExtractor(StateSpec(source="obs", indices=[0, 2]), 2)
    np.testing.assert_array_equal(scattered.read_tensors(obs, {}, "policy").numpy(), [[0.5, 2.0], [1.0, 4.0]])
    from_extras = StateExtractor(StateSpec(source="info", key="terminal_state"), 2)
    got = from_extras.read_tensors(obs, {"terminal_state": torch.ones(4)})
    assert tuple(got.shape) == (2, 2)
    with pytest.raises(ValueError, match=r"state.key 'terminal_state' is not in the env's extras"):
        from_extras.read_tensors(obs, {})
    with pytest.raises(ValueError, match="state.source='expression' cannot be read from an rsl-rl VecEnv"):
        StateExtractor(StateSpec(**SPECS["expression"]), 2).read_tensors(obs, {})
