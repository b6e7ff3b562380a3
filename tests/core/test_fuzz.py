"""Fuzzing: generated configs, valid and broken, and state arrays give a result or the project's own error."""

import warnings

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from ttr_core.errors import TTRError  # noqa: E402
from ttr_core.pipeline import TTRProblem  # noqa: E402
from ttr_core.problem.cells import BIG  # noqa: E402

JUNK = st.one_of(st.none(), st.text(max_size=12), st.integers(-10**20, 10**20), st.floats(allow_nan=True),
                 st.lists(st.integers(-3, 3), max_size=4), st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
                 st.sampled_from(["pi", "2*pi", "-pi/4", "1/0", "9**9**9", "1e999", "nan", "x"]))
MODELS = {"isotropic": (lambda d: {"dim": d}), "double_integrator": (lambda d: {}), "dubins": (lambda d: {})}
DIMS = {"isotropic": None, "double_integrator": 2, "dubins": 3}


@st.composite
def configs(draw):
    """A small TTR config, each field possibly replaced by junk."""
    name = draw(st.sampled_from(sorted(MODELS)))
    ndim = DIMS[name] or draw(st.integers(1, 3))
    shape = [draw(st.integers(3, 9)) for _ in range(ndim)]
    lower = [-1.0] * ndim
    upper = [1.0] * (ndim - 1) + ["2*pi" if name == "dubins" else 1.0]
    config = {
        "model": {"name": name, "params": MODELS[name](ndim)},
        "grid": {"lower": lower if name != "dubins" else [-1.0, -1.0, 0.0], "upper": upper, "shape": shape,
                 **({"periodic": [2]} if name == "dubins" else {})},
        "goal": {"type": "ball", "center": [0.0] * min(ndim, 2), "radius": draw(st.floats(0.05, 1.5)),
                 "dims": list(range(min(ndim, 2)))},
        "solver": {"name": draw(st.sampled_from(["semi_lagrangian", "lax_friedrichs", "value_iteration"])),
                   "settings": {"max_sweeps": 60} if draw(st.booleans()) else {}},
    }
    if draw(st.booleans()):
        config["obstacles"] = [{"type": "box", "lower": [0.3] * min(ndim, 2), "upper": [0.6] * min(ndim, 2),
                                "dims": list(range(min(ndim, 2)))}]
    for _ in range(draw(st.integers(0, 2))):  # corrupt up to two fields
        section = draw(st.sampled_from(sorted(config)))
        if isinstance(config[section], dict) and config[section] and draw(st.booleans()):
            key = draw(st.sampled_from(sorted(config[section])))
            config[section][key] = draw(JUNK)
        else:
            config[section] = draw(JUNK)
    return config


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
@given(configs())
def test_any_config_solves_or_raises_a_project_error(config):
    """from_config + solve on a generated config returns a TTR or raises a TTRError; nothing else escapes."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            problem = TTRProblem.from_config(config)
            ttr = problem.solve()
        except TTRError:
            return
    values = ttr.values
    assert not np.isnan(values).any()  # every cell is a time or +inf (unreachable), never NaN
    assert not np.isneginf(values).any()
    finite = values[np.isfinite(values)]
    assert (finite >= -0.01).all()  # a time, up to the interpolation's rounding at the goal's edge
    assert (finite < BIG / 2).all()  # never-reached cells are reported as inf, not as the solver's BIG


STATES = st.one_of(
    st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=3, max_size=3), min_size=1, max_size=8),
    st.lists(st.lists(st.floats(-2, 2), min_size=1, max_size=5), min_size=1, max_size=3),
    st.lists(st.floats(allow_nan=True), max_size=4),
    st.sampled_from([[], [[]], "abc", None, [[1, 2, "x"]], [[1, 2], [1, 2, 3]]]),
)


@pytest.fixture(scope="module")
def dubins_ttr():
    return TTRProblem.from_config({
        "model": {"name": "dubins"}, "grid": {"lower": [-1, -1, 0], "upper": [1, 1, "2*pi"], "shape": [9, 9, 8],
                                              "periodic": [2]},
        "goal": {"type": "ball", "center": [0, 0], "radius": 0.4, "dims": [0, 1]}}).solve()


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture],
          derandomize=True)
@given(STATES)
def test_any_state_array_evaluates_or_raises_a_project_error(dubins_ttr, states):
    """phi of a generated state array (NaN, inf, wrong shapes, junk) is an array or a TTRError, never a crash."""
    try:
        phi = dubins_ttr(states)
    except TTRError:
        return
    array = states
    array = np.asarray(array, dtype=float)
    phi = np.atleast_1d(phi)  # one state (3,) gives a float
    array = array.reshape(-1, 3)
    assert phi.shape == (len(array),)
    ordinary = (np.abs(array) < 1e6).all(1)  # finite and not absurdly far: a number; NaN rows stay NaN
    assert np.isfinite(phi[ordinary]).all()
    assert np.isnan(phi[np.isnan(array).any(1)]).all()
