"""Hook specifications of the ``ttr`` plugin system.

A plugin is any module or object with functions named after these hooks and
decorated with :data:`hookimpl`. Built-in plugins (``ttr_plugins.models``,
``ttr_plugins.solvers``, ``ttr_plugins.transforms``) and third-party plugins
from the ``ttr`` entry-point group are registered the same way; see
:func:`ttr_core.plugins.registry.get_plugin_manager`.

Example plugin module::

    from ttr_core import hookimpl
    from my_pkg.unicycle import Unicycle

    @hookimpl
    def ttr_register_models():
        return {"unicycle": Unicycle}
"""

from __future__ import annotations

import pluggy

PROJECT_NAME = "ttr"
ENTRY_POINT_GROUP = "ttr"

hookspec = pluggy.HookspecMarker(PROJECT_NAME)
hookimpl = pluggy.HookimplMarker(PROJECT_NAME)


@hookspec
def ttr_register_models() -> dict[str, type]:
    """Register approximate dynamics models.

    Called once by :class:`~ttr_core.plugins.registry.Registry` when it is built, on every
    registered plugin. Every result is collected; a name that two plugins return
    raises :class:`~ttr_core.errors.DuplicatePluginError` naming both.

    :returns: A mapping of model name to a :class:`~ttr_core.problem.dynamics.Dynamics`
        subclass, e.g. ``{"dubins": DubinsCar}``, or to a factory that builds one from
        the config's ``params`` as keywords (``{"casadi": CasadiDynamics.from_expressions}``).
    """


@hookspec
def ttr_register_solvers() -> dict[str, type]:
    """Register TTR solvers.

    Called once when the registry is built, on every registered plugin. Every
    result is collected; duplicate names raise.

    :returns: A mapping of solver name to a :class:`~ttr_core.solve.solver.Solver` subclass.
    """


@hookspec
def ttr_register_transforms() -> dict[str, type]:
    """Register reward transforms.

    Called once when the registry is built, on every registered plugin. Every
    result is collected; duplicate names raise.

    :returns: A mapping of transform name to a
        :class:`~ttr_core.runtime.transform.RewardTransform` subclass.
    """


@hookspec
def ttr_register_tasks() -> dict[str, object]:
    """Register tasks: envs a config can name, built-in or from a task package.

    Called once when the registry is built, on every registered plugin. Every result is
    collected; duplicate names raise. The core never imports a task: it keeps the record, and
    ``ttr_tasks.register_tasks`` registers every task with gymnasium, so ``gym.make(name)``
    (or a config's ``env: name``) finds a third-party task as it finds a built-in one.

    :returns: A mapping of env id to a :class:`~ttr_core.plugins.task.Task`, e.g.
        ``{"MyRobot-v0": Task("my_pkg.envs:MyRobotEnv", max_episode_steps=500)}``.
    """


@hookspec
def ttr_add_cli_commands(subparsers: object) -> None:
    """Add subcommands to the ``ttr`` command line.

    Called once by :func:`ttr_core.cli.main.build_parser` on every registered plugin.

    :param subparsers: the ``argparse`` sub-parser action of ``ttr``; call
        ``subparsers.add_parser(name, help=...)`` and ``set_defaults(func=handler)``,
        where ``handler(args) -> int`` returns the exit code.
    """


@hookspec
def ttr_config_schema() -> type:
    """Extend the config language with the sections a plugin reads.

    Called once when the registry is built. The core validates every TTR config against
    the union of the returned schemas, so a config written for a plugin (for example the
    env-wrapping configs of :mod:`ttr_adapters.config`, with ``env``, ``state`` and
    ``transform`` sections) solves as a TTR problem, and its extra sections are still
    checked. The core itself never imports the plugin.

    :returns: A subclass of :class:`~ttr_core.config.schema.TTRConfig`.
    """


@hookspec
def ttr_unavailable_plugins() -> dict[str, dict[str, str]]:
    """Name the plugins a distribution provides but cannot load here, and how to get them.

    Called once when the registry is built. ``ttr plugins`` lists them, and looking one up
    (a config's ``model.name``) says what to install instead of "unknown model".

    :returns: ``{kind: {name: hint}}``, ``kind`` one of ``"model"``, ``"solver"``,
        ``"transform"``; e.g. ``{"model": {"casadi": 'pip install "ttr-shaping[casadi]"'}}``.
    """


HOOK_KINDS = {
    "ttr_register_models": "model",
    "ttr_register_solvers": "solver",
    "ttr_register_transforms": "transform",
    "ttr_register_tasks": "task",
}
"""Each hook's name and the plugin kind it registers."""
