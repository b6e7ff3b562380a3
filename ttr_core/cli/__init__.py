"""The ``ttr`` command line (:mod:`~ttr_core.cli.main`): ``ttr solve`` and ``ttr check``
(:mod:`~ttr_core.cli.solve`), ``ttr info``, ``plot`` and ``cache`` (:mod:`~ttr_core.cli.artifacts`);
plugins add their own commands (``ttr experiment``, ``ttr fit``)."""

from ttr_core.cli.main import build_parser, main

__all__ = ["build_parser", "main"]
