"""Fuzzing beyond tests/core/test_fuzz.py (issue 30): runtime states on every grid shape with huge, NaN and
infinite values through every lookup path; random bytes and forged metadata as cache entries; YAML text with
aliases, nesting and unicode. Each gives a result or the project's own error, never a crash or a silent NaN."""

import json
import warnings

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from ttr_core.artifact.ttr import TTRFunction  # noqa: E402
from ttr_core.errors import TTRError  # noqa: E402
from ttr_core.problem.grid import Grid  # noqa: E402

EXTREMES = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(
    [1e308, -1e308, 1.5e308, 2.0**40, -(2.0**40), 2.0**41, 1e-320, 0.0, -0.0]))
FUZZ = settings(max_examples=60, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@st.composite
def grids_and_states(draw):
    """A 1- to 4-D grid up to 301 x 301 x 16 cells, some axes periodic, values with +inf cells, and states."""
    ndim = draw(st.integers(1, 4))
    shape = tuple(draw(st.sampled_from([2, 3, 5, 16, 41] + ([301] if ndim <= 2 else []))) for _ in range(ndim))
    periodic = tuple(d for d in range(ndim) if draw(st.booleans()))
    grid = Grid((-1.0,) * ndim, (1.0,) * ndim, shape, periodic)
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    values = rng.uniform(0.0, 5.0, shape)
    values[rng.random(shape) < 0.2] = np.inf
    values.flat[0] = 0.0
    rows = draw(st.integers(1, 5))
    states = np.array([[draw(st.one_of(EXTREMES, st.floats(-2, 2))) for _ in range(ndim)] for _ in range(rows)])
    return TTRFunction(values, grid), states


@FUZZ
@given(grids_and_states())
def test_any_state_on_any_grid_reads_a_value_or_nan_flagged_outside(case):
    """numpy batch, single state and torch agree: a readable state gets a finite value in [0, cap]; an
    unreadable one (NaN, an infinite or absurd periodic coordinate) gets NaN flagged outside. No crash."""
    ttr, states = case
    values, outside = ttr.evaluate(states)
    for k, state in enumerate(states):
        one, one_outside = ttr.evaluate_one(state)
        assert (np.isnan(one) and np.isnan(values[k])) or one == pytest.approx(values[k]), (state, one, values[k])
        assert one_outside == bool(outside[k])
        if np.isnan(values[k]):
            assert outside[k]
        else:
            assert 0.0 <= values[k] <= ttr.cap + 1e-9
    torch = pytest.importorskip("torch")
    t_values, t_outside = ttr.evaluate(torch.as_tensor(states))
    np.testing.assert_array_equal(np.isnan(t_values.numpy()), np.isnan(values))
    finite = ~np.isnan(values)
    np.testing.assert_allclose(t_values.numpy()[finite], values[finite], rtol=1e-9, atol=1e-9)


@FUZZ
@given(st.lists(st.lists(EXTREMES, min_size=2, max_size=2), min_size=1, max_size=6))
def test_the_reward_function_raises_or_is_finite(states):
    """TTRRewardFunction on any 2-D state batch: finite rewards, or RuntimeStateError (state.nan: raise)."""
    from ttr_adapters.batch import TTRRewardFunction
    from ttr_adapters.nan_policy import RuntimeStateError

    fn = _point_reward()
    states = np.array(states)
    try:
        out = fn(states, env_reward=np.zeros(len(states)), terminated=np.zeros(len(states), bool))
    except RuntimeStateError:
        assert np.isnan(states).any() or np.isinf(states).any()
        return
    assert np.isfinite(out.reward).all()
    assert isinstance(fn, TTRRewardFunction)


_CACHE: dict = {}


def _point_reward():
    if "fn" not in _CACHE:
        from ttr_adapters.batch import TTRRewardFunction

        _CACHE["fn"] = TTRRewardFunction("examples/point_ttr.yaml")
    return _CACHE["fn"]


METADATA = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=False), st.text(max_size=8)),
    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=12)


@FUZZ
@given(st.one_of(st.binary(max_size=400), st.tuples(METADATA, st.sampled_from(["values", "none", "float32"]))))
def test_any_cache_entry_loads_or_is_a_cache_error(tmp_path_factory, entry):
    """Random bytes, or an archive with forged metadata: load_ttr returns a verified artifact or raises
    CacheError; the cache's get() recomputes (None), never crashes."""
    from ttr_core.artifact.cache import TTRCache
    from ttr_core.artifact.load import load_ttr

    folder = tmp_path_factory.mktemp("entry")
    path = folder / ("0" * 32 + ".npz")
    if isinstance(entry, bytes):
        path.write_bytes(entry)
    else:
        metadata, values = entry
        arrays = {"values": np.zeros((2, 2))} if values == "values" else {}
        if values == "float32":
            arrays = {"values": np.zeros((2, 2), np.float32)}
        np.savez(path, written_by_ttr_shaping=np.array(1), metadata=np.array(json.dumps(metadata)), **arrays)
    try:
        load_ttr(path)
    except TTRError:
        pass
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert TTRCache(folder).get("0" * 32) is None


YAML_PIECES = st.sampled_from(["a: 1\n", "b: &x [1, 2]\n", "c: *x\n", "d: [*x, *x]\n", "e: {f: {g: {h: 1}}}\n",
                               "ü: 'ñ'\n", "a: 2\n", "- 1\n", "k: !!python/object:os.system 'echo'\n",
                               "z: [[[[[[1]]]]]]\n", "m: {<<: {q: 1}, r: 2}\n", "\t: x\n", "n: 1e999\n"])


@FUZZ
@given(st.lists(YAML_PIECES, min_size=1, max_size=8))
def test_any_yaml_text_reads_or_is_a_config_error(tmp_path_factory, pieces):
    """Aliases, merges, nesting, unicode, duplicate keys and python tags: a dict or one ConfigError."""
    from ttr_core.config.schema import read_yaml
    from ttr_core.errors import ConfigError

    path = tmp_path_factory.mktemp("yaml") / "c.yaml"
    path.write_text("".join(pieces), encoding="utf-8")
    try:
        assert isinstance(read_yaml(path), dict)
    except ConfigError:
        pass
