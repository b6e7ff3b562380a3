"""Stage 3 of the core's flow, the artifact: a solved TTR, its interpolation, its file and its cache.

What every artifact shares (:mod:`~ttr_core.artifact.base`), the grid TTR
(:mod:`~ttr_core.artifact.ttr`) and the decomposed one (:mod:`~ttr_core.artifact.decomposed_ttr`),
their multilinear interpolation in numpy and torch (:mod:`~ttr_core.artifact.interpolate`,
:mod:`~ttr_core.artifact.multilinear`), loading a file (:mod:`~ttr_core.artifact.load`), the
content-addressed cache (:mod:`~ttr_core.artifact.cache`) and slice figures
(:mod:`~ttr_core.artifact.plotting`).
"""
