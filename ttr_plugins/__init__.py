"""Built-in plugins of ttr-shaping: models, solvers, reward transforms and envs.

They are registered through :func:`ttr_core.registry.get_plugin_manager` exactly
as third-party plugins are.
"""
