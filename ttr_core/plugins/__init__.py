"""The plugin system: the ``ttr`` hook specifications and the registry built from the ``ttr`` entry points.

Models, solvers, transforms, tasks, config sections and CLI commands all arrive through
:mod:`~ttr_core.plugins.hookspecs`; :mod:`~ttr_core.plugins.loading` loads the entry points and
:mod:`~ttr_core.plugins.registry` looks names up.
"""
