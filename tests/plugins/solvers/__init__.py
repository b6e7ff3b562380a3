"""Tests of the built-in solvers; :func:`solve_ignoring_convergence` is shared by their test modules."""

import warnings

from ttr_core.errors import NotConvergedWarning


def solve_ignoring_convergence(solver, *args, **kwargs):
    """``solver.solve(*args, **kwargs)`` with NotConvergedWarning silenced (tests that cap sweeps on purpose)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NotConvergedWarning)
        return solver.solve(*args, **kwargs)
