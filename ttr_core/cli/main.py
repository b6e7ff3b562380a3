"""The ``ttr`` command line: list plugins, check and solve a config (cached), describe artifacts, plot slices.

Run ``ttr --help`` for usage.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence

from ttr_core.cli.artifacts import _cmd_cache, _cmd_info, _cmd_plot
from ttr_core.cli.solve import _cmd_check, _cmd_solve
from ttr_core.errors import TTRError


def _cmd_plugins(args: argparse.Namespace) -> int:
    from ttr_core.plugins.registry import get_registry
    from ttr_core.plugins.task import Task

    registry = get_registry()
    for kind, table in registry.entries.items():
        print(f"{kind}s:")
        for name, entry in sorted(table.items()):
            if isinstance(entry.cls, Task):  # a record naming its env, not a class
                where = entry.cls.entry_point or f"{entry.cls.vector_entry_point} (batched)"
            else:
                where = f"{getattr(entry.cls, '__module__', '?')}.{getattr(entry.cls, '__qualname__', type(entry.cls).__name__)}"
            print(f"  {name:<20} {where}  [{entry.distribution}]")
        for name, hint in sorted(registry.unavailable.get(kind, {}).items()):
            print(f"  {name:<20} unavailable: {hint}")
    return 0


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("ttr-shaping")
    except PackageNotFoundError:
        return "unknown (not installed)"


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``ttr`` command."""
    common = argparse.ArgumentParser(add_help=False)  # options accepted before or after the command
    common.add_argument("--cache-dir", default=argparse.SUPPRESS,
                        help="cache folder (default: $TTR_CACHE_DIR or the user cache)")
    common.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                        help="log what the library does (solves, cache hits and writes, plugins) to stderr")
    parser = argparse.ArgumentParser(prog="ttr", description="Time-to-reach reward shaping.", parents=[common])
    parser.add_argument("--version", action="version", version=f"ttr-shaping {_version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("plugins", help="list registered models, solvers and transforms",
                   parents=[common]).set_defaults(func=_cmd_plugins)
    solve = sub.add_parser("solve", help="solve a TTR config, or load it from the cache", parents=[common])
    solve.add_argument("config", help="a TTR config or an env-wrapping config (YAML)")
    solve.add_argument("-o", "--output", default=None, help="also save the TTR artifact to this .npz path")
    solve.add_argument("--force", action="store_true", help="solve again even if cached, and replace the entry")
    solve.set_defaults(func=_cmd_solve)
    check = sub.add_parser("check", help="validate a config and estimate its solve, without solving", parents=[common])
    check.add_argument("config", help="a TTR config or an env-wrapping config (YAML)")
    check.set_defaults(func=_cmd_check)
    info = sub.add_parser("info", help="describe a saved TTR artifact (.npz)", parents=[common])
    info.add_argument("file", help="a .npz file written by `ttr solve -o` or found in the cache")
    info.set_defaults(func=_cmd_info)
    plot = sub.add_parser("plot", help="write 2-D slices of a TTR function as a PNG", parents=[common])
    plot.add_argument("config", help="a TTR config or an env-wrapping config (YAML)")
    plot.add_argument("-o", "--output", default=None, help="PNG path (default: <config name>.png)")
    plot.add_argument("--dims", default="0,1", help="the two plotted state dimensions (default 0,1)")
    plot.add_argument("--slices", default=None, help="comma-separated values of the sliced dimension")
    plot.add_argument("--slice-dim", type=int, default=None, help="the sliced dimension (default: first not plotted)")
    plot.set_defaults(func=_cmd_plot)
    cache = sub.add_parser("cache", help="list or clear cached TTR functions", parents=[common])
    cache.add_argument("action", choices=["list", "clear"], help="list: each entry's key, size, model and grid")
    cache.set_defaults(func=_cmd_cache)

    _add_plugin_commands(sub)  # e.g. `ttr experiment`
    return parser


def _add_plugin_commands(subparsers: argparse._SubParsersAction) -> None:
    """Each plugin's ``ttr_add_cli_commands`` on its own: one that raises, or that takes a built-in
    command's name, is skipped with a warning naming it, and every other command still works."""
    import warnings

    from ttr_core.errors import PluginLoadError, PluginWarning
    from ttr_core.plugins.registry import STRICT_ENV, get_registry, strict_plugins

    pm = get_registry().pm
    for impl in pm.hook.ttr_add_cli_commands.get_hookimpls():
        before = dict(subparsers.choices)
        try:
            impl.function(subparsers=subparsers)
        except Exception as exc:  # noqa: BLE001 - the plugin's failure, reported as its own
            for name in set(subparsers.choices) - set(before):  # nothing half-added stays
                del subparsers.choices[name]
            subparsers._choices_actions[:] = [a for a in subparsers._choices_actions if a.dest in before]
            message = (f"plugin {impl.plugin_name!r}: ttr_add_cli_commands() raised {type(exc).__name__}: "
                       f"{str(exc)[:200]}; its commands are skipped")
            if strict_plugins():
                raise PluginLoadError(message, plugin=impl.plugin_name) from None
            warnings.warn(f"{message} (set {STRICT_ENV}=1 to make this an error)", PluginWarning, stacklevel=2)


def _logged_packages() -> list[str]:
    """``ttr_core`` and the top-level package of every registered plugin (built-in or installed)."""
    from ttr_core.plugins.registry import get_registry

    packages = {"ttr_core"}
    for _, plugin in get_registry().pm.list_name_plugin():
        packages.add(getattr(plugin, "__name__", type(plugin).__module__).split(".")[0])
    return sorted(packages)


def _log_to_stderr() -> None:
    """Show the library's INFO records on stderr (``-v``), once per process."""
    handler = logging.StreamHandler()  # the current sys.stderr
    handler.setFormatter(logging.Formatter("ttr: %(name)s: %(message)s"))
    for name in _logged_packages():
        log = logging.getLogger(name)
        log.handlers = [h for h in log.handlers if not getattr(h, "_ttr_cli", False)]
        handler._ttr_cli = True  # type: ignore[attr-defined]
        log.addHandler(handler)
        log.setLevel(logging.INFO)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``ttr`` console script; returns the exit code."""
    try:
        parser = build_parser()
    except TTRError as exc:  # a broken plugin in strict mode
        print(f"ttr: error: {exc}", file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    args.cache_dir = getattr(args, "cache_dir", None)  # --cache-dir before or after the command, or neither
    if getattr(args, "verbose", False):
        _log_to_stderr()
    try:
        return args.func(args)
    except TTRError as exc:
        print(f"ttr: error: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:  # an optional package that a command needs
        from ttr_core.extras import install_hint

        print(f"ttr: error: the optional package {exc.name!r} is not installed: {install_hint(exc.name or '')}",
              file=sys.stderr)
        return 2
    except OSError as exc:  # a missing file, a directory given as a file, an unreadable folder
        print(f"ttr: error: {exc.strerror or exc}: {exc.filename!r}" if exc.filename else f"ttr: error: {exc}",
              file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
