"""The scalar version of each built-in formula (ttr_core.runtime.scalar_formula) gives the formula's own bits."""

import math

import numpy as np
import pytest

from ttr_core.runtime.elementwise import minimum, not_, where
from ttr_core.runtime.scalar_formula import scalar_formula
from ttr_plugins.transforms.rewards import distance_step, env_step, sparse_step, ttr_step
from ttr_plugins.transforms.shaping import (
    distance_potential_step,
    distance_progress_step,
    potential_step,
    progress_step,
)
from ttr_plugins.transforms.step import Step

FORMULAS = {sparse_step: 2, env_step: 0, ttr_step: 5, distance_step: 3, potential_step: 4,
            distance_potential_step: 3, progress_step: 5, distance_progress_step: 3}


def _steps(rng, n=300):
    for _ in range(n):
        flags = [bool(v) for v in rng.random(5) < 0.3]
        yield Step(float(rng.uniform(0, 9)), float(rng.uniform(0, 9)), *flags, float(rng.normal()),
                   float(rng.uniform(0, 5)), float(rng.uniform(0, 5)), float(rng.uniform(0.9, 1.0)))


@pytest.mark.parametrize("formula", list(FORMULAS), ids=lambda f: f.__name__)
def test_scalar_version_equals_the_formula_bit_for_bit(formula):
    """On random steps and numbers (with inf bounds and NaN for 'none'), both give identical tuples."""
    rng = np.random.default_rng(0)
    scalar = scalar_formula(formula)
    assert scalar is not formula and scalar_formula(formula) is scalar  # derived once, cached
    choices = [0.5, 2.0, math.inf, math.nan, -400.0, 1000.0]
    for x in _steps(rng):
        numbers = [float(rng.choice(choices)) for _ in range(FORMULAS[formula])]
        expected, got = formula(x, *numbers), scalar(x, *numbers)
        assert len(expected) == len(got)
        for e, g in zip(expected, got, strict=True):
            assert (math.isnan(e) and math.isnan(g)) or e == g


def test_selections_are_written_out():
    """where/not_/minimum become a conditional, a negation and a compare; NaN stays NaN in the minimum."""
    def f(a, b, c):
        return where(not_(c), minimum(a, b), -1.0)

    fast = scalar_formula(f)
    assert fast(3.0, 2.0, False) == 2.0 and fast(3.0, 2.0, True) == -1.0
    assert math.isnan(fast(math.nan, 2.0, False))
    assert "where" not in fast.__code__.co_names and "not_" not in fast.__code__.co_names


def test_bound_arguments_become_constants_and_leave_the_signature():
    """bind: the arguments fixed to numbers are constants in the code; signature: the given order, extra names
    ignored; extra_parts: more dict entries, after the formula's parts."""
    def f(a, b, c):
        return where(a > b, a * c, b), a - b

    fast = scalar_formula(f, parts=("diff",), bind={"c": 2.0}, signature=("b", "unused", "a"),
                          extra_parts={"a_too": "a", "diff": "b"})
    assert fast(1.0, None, 3.0) == (6.0, {"diff": 2.0, "a_too": 3.0})  # "diff" keeps the formula's value
    assert fast(5.0, None, 3.0) == (5.0, {"diff": -2.0, "a_too": 3.0})
    assert "c" not in fast.__code__.co_varnames and 2.0 in fast.__code__.co_consts


def test_a_signature_must_name_every_argument_not_bound():
    def f(a, b):
        return a + b

    with pytest.raises(ValueError, match=r"arguments \['b'\] are neither in the signature nor bound"):
        scalar_formula(f, signature=("a",))
    with pytest.raises(ValueError, match="extra_parts needs parts"):
        scalar_formula(f, extra_parts={"x": "a"})
