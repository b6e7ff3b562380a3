"""Fitting a model to an env: observed transitions (:mod:`~ttr_core.fit.transitions`), a model's
numeric parameters (:mod:`~ttr_core.fit.model_params`) and the fit itself (:mod:`~ttr_core.fit.model_fit`),
the engine of ``ttr fit``."""
