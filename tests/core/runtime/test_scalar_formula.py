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
