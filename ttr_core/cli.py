"""The ``ttr`` command line: list plugins, check and solve a config (cached), describe artifacts, plot slices.

Run ``ttr --help`` for usage.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ttr_core.errors import TTRError


def _cmd_plugins(args: argparse.Namespace) -> int:
    from ttr_core.registry import get_registry

    registry = get_registry()
    for kind, table in registry.entries.items():
        print(f"{kind}s:")
        for name, entry in sorted(table.items()):
            where = f"{getattr(entry.cls, '__module__', '?')}.{getattr(entry.cls, '__qualname__', type(entry.cls).__name__)}"
            print(f"  {name:<20} {where}  [{entry.distribution}]")
        for name, hint in sorted(registry.unavailable.get(kind, {}).items()):
            print(f"  {name:<20} unavailable: {hint}")
    return 0


def _progress_bar(desc: str):  # noqa: ANN202 - returns (callback, closer)
    from tqdm.auto import tqdm

    bars: list = []  # created on the first report, so a cache hit shows no bar

    def callback(p) -> None:  # noqa: ANN001
        if not bars:
            bars.append(tqdm(desc=desc, unit="sweep", leave=False, file=sys.stderr, mininterval=0.5))
        bars[0].set_postfix_str(f"{p.stage} residual={p.residual:.2e}", refresh=False)
        bars[0].update(1)

    def close() -> None:
        for bar in bars:
            bar.close()

    return callback, close


def _solve(config: str, cache_dir: str | None, force: bool = False):  # noqa: ANN202
    from ttr_core.cache import TTRCache
    from ttr_core.problem import TTRProblem

    problem = TTRProblem.from_config(config)
    cache = TTRCache(cache_dir)
    callback, close = _progress_bar("solving TTR")
    start = time.perf_counter()
    try:
        if force:  # solve again and replace the cached entry
            ttr, hit = problem.solve(progress=callback), False
            cache.put(problem.key, ttr)
        else:
            ttr, hit = problem.solve_cached(cache, progress=callback)
    finally:
        close()
    return problem, cache, ttr, hit, time.perf_counter() - start


def _per_agent(args: argparse.Namespace, command) -> int | None:  # noqa: ANN001
    """Run ``command`` once per agent of a ``common`` / ``agents`` config (:mod:`ttr_core.agents`), each
    under an ``agent NAME:`` header; None for a config of one system."""
    from ttr_core.agents import agent_configs, is_per_agent
    from ttr_core.config import read_yaml

    data = read_yaml(args.config)
    if not is_per_agent(data):
        return None
    from ttr_core.errors import ConfigError

    sections = agent_configs(data)
    print(f"{args.config}: {len(sections)} agents ({', '.join(sections)}), one TTR each")
    for name, section in sections.items():
        try:
            command(args, section, f"agents.{name}")
        except ConfigError as exc:  # name the agent whose section is wrong
            field = f"agents.{name}" + (f".{exc.field}" if exc.field else "")
            raise ConfigError(f"agents.{name} (common merged with its section): {exc}", field=field,
                              value=exc.value) from None
    return 0


def _cmd_solve(args: argparse.Namespace) -> int:
    from ttr_core.agents import is_per_agent
    from ttr_core.config import read_yaml

    if args.output and is_per_agent(read_yaml(args.config)):  # before any solve
        from ttr_core.errors import ConfigError

        raise ConfigError("-o saves one TTR; a per-agent config has one per agent: solve each agent's section "
                          "on its own to save it", field="--output", value=args.output)
    done = _per_agent(args, _solve_one)
    return done if done is not None else _solve_one(args, args.config, args.config)


def _solve_one(args: argparse.Namespace, config, label: str) -> int:  # noqa: ANN001
    problem, cache, ttr, hit, elapsed = _solve(config, args.cache_dir, force=args.force)
    source = "loaded from cache" if hit else "solved"
    if label != args.config:  # one agent of a per-agent config
        print(f"{label}:")
    values = np.concatenate([t.values.ravel() for _, t in getattr(ttr, "components", [((), ttr)])])
    finite = values[np.isfinite(values)]
    print(f"{source} in {elapsed:.3f} s: {cache.path(problem.key)}")
    print(f"  model: {type(problem.model).__name__} {problem.model.params()}")
    print(f"  grid: {problem.grid.shape} points, solver: {problem.solver} {problem.settings}{_default_note(config)}")
    stats = ttr.metadata.get("solve_stats")
    if stats:
        print(f"  solver stats: {stats}")
    print(
        f"  TTR: min {finite.min():.4g}, max {finite.max():.4g}, mean {finite.mean():.4g}; "
        f"unreachable cells: {values.size - finite.size} of {values.size}"
    )
    if args.output:
        print(f"  saved to {ttr.save(args.output)}")
    return 0


def _plot_arguments(args: argparse.Namespace, ndim: int) -> tuple[tuple[int, int], int | None, list[float] | None]:
    """``(dims, slice_dim, slices)`` of ``ttr plot``, checked against the grid's ``ndim``.

    Raises:
        ConfigError: naming the option, the value and what it must be.
    """
    from ttr_core.config import parse_number
    from ttr_core.errors import ConfigError

    try:
        dims = tuple(int(d) for d in args.dims.split(","))
    except ValueError:
        dims = ()
    if len(dims) != 2 or len(set(dims)) != 2 or not all(0 <= d < ndim for d in dims):
        raise ConfigError(f"--dims {args.dims!r}: give two different state dimensions in 0..{ndim - 1}, e.g. 0,1",
                          field="--dims", value=args.dims)
    if args.slice_dim is not None and (not 0 <= args.slice_dim < ndim or args.slice_dim in dims):
        raise ConfigError(f"--slice-dim {args.slice_dim}: give a dimension in 0..{ndim - 1} other than --dims {dims}",
                          field="--slice-dim", value=args.slice_dim)
    slices = None
    if args.slices:
        try:
            slices = [float(parse_number(v.strip())) for v in args.slices.split(",")]
        except ValueError as exc:
            raise ConfigError(f"--slices {args.slices!r}: {exc}", field="--slices", value=args.slices) from None
    return dims, args.slice_dim, slices


def _default_note(config: str | dict) -> str:
    """`` (the default ...)`` when the config names no solver."""
    from ttr_core.config import read_yaml

    if "solver" in (config if isinstance(config, dict) else read_yaml(config)):
        return ""
    return " (the default, as the config has no solver section: the fastest and most accurate built-in)"


def _cmd_plot(args: argparse.Namespace) -> int:
    from ttr_core.plotting import plot_slices
    from ttr_core.problem import TTRProblem

    dims, slice_dim, slices = _plot_arguments(args, TTRProblem.from_config(args.config).grid.ndim)
    problem, _, ttr, hit, elapsed = _solve(args.config, args.cache_dir)
    out = Path(args.output or Path(args.config).with_suffix(".png").name)
    if out.suffix == "":  # matplotlib would add .png: say the name it writes
        out = out.with_suffix(".png")
    angles = slices if slices is not None else [-math.pi / 4, 0.0, math.pi / 2, 3 * math.pi / 4]
    plot_slices(ttr, problem, out, slice_values=angles, dims=dims, slice_dim=slice_dim)
    print(f"{'loaded' if hit else 'solved'} in {elapsed:.3f} s; wrote {out}")
    return 0


def _describe(metadata: dict) -> str:
    """``model(params) on grid shape, solver`` from an artifact's metadata."""
    model = metadata.get("model", {})
    grid = metadata.get("grid", {})
    name = str(model.get("class", "?")).rsplit(".", 1)[-1]
    solver = metadata.get("solver", "?")
    solver = solver.get("name", "?") if isinstance(solver, dict) else solver
    return f"{name} {model.get('params', {})} on {grid.get('shape', '?')}, solver {solver}"


def _cmd_cache(args: argparse.Namespace) -> int:
    from ttr_core.cache import TEMP_GRACE_S, TTRCache
    from ttr_core.load import load_ttr

    cache = TTRCache(args.cache_dir)
    foreign, temporary = cache.foreign(), cache.temporary_files()
    if args.action == "clear":
        print(f"removed {cache.clear()} files from {cache.directory}")
        left = len(cache.temporary_files())
        if foreign:
            print(f"left alone {len(foreign)} files named like entries that the cache did not write: "
                  + ", ".join(p.name for p in foreign[:5]) + (" ..." if len(foreign) > 5 else ""))
        if left:
            print(f"kept {left} temporary files written in the last {TEMP_GRACE_S:.0f} s (a solve may be writing them)")
        return 0
    print(cache.directory)
    for path in cache.entries():
        try:
            artifact = load_ttr(path)  # the full check: members, shape, dtype, content hash
            described = _describe(artifact.metadata)
        except TTRError as exc:  # a damaged entry is listed, not fatal
            described = f"corrupted, recomputed on next use ({str(exc)[:160]})"
        print(f"  {path.stem}  {path.lstat().st_size / 1e6:7.2f} MB  {described}")
    for path in foreign:
        print(f"  {path.name}: not written by the cache, left alone")
    if temporary:
        size = sum(p.lstat().st_size for p in temporary) / 1e6
        print(f"  {len(temporary)} temporary files ({size:.1f} MB) of interrupted writes; `ttr cache clear` removes "
              "those older than a minute")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    from ttr_core.artifact import read_artifact_file
    from ttr_core.load import load_ttr

    load_ttr(args.file)  # the full check first: members, shape, dtype, content hash (one line if it fails)
    arrays, metadata = read_artifact_file(args.file)
    print(f"{args.file}: {_describe(metadata)}")
    solver = metadata.get("solver")
    if isinstance(solver, dict):
        print(f"  solver settings: {solver.get('settings', {})}")
    for key in ("goal", "obstacles", "solve_stats", "library_version", "content_hash"):
        if metadata.get(key) is not None:
            print(f"  {key}: {metadata[key]}")
    for name, values in arrays.items():
        finite = values[np.isfinite(values)] if values.dtype.kind == "f" else values
        summary = f", min {finite.min():.4g}, max {finite.max():.4g}" if values.dtype.kind == "f" and finite.size else ""
        print(f"  {name}: {values.dtype} {list(values.shape)}{summary}")
    return 0


def _cmd_check(args: argparse.Namespace) -> int:
    done = _per_agent(args, _check_one)
    return done if done is not None else _check_one(args, args.config, args.config)


def _check_one(args: argparse.Namespace, source, label: str) -> int:  # noqa: ANN001
    from ttr_core.cache import TTRCache
    from ttr_core.problem import TTRProblem, load_problem_config

    config = load_problem_config(source)
    problem = TTRProblem.from_config(config)
    size = problem.size()
    cached = TTRCache(args.cache_dir).path(problem.key).exists()
    print(f"{label}: valid")
    transform = getattr(config, "transform", None)  # env-wrapping schemas (a plugin's) have one
    if transform is not None:
        default = "" if "transform" in config.model_fields_set else " (the default: the config names no transform)"
        print(f"  reward: {transform.name} {transform.params}{default}")
    print(f"  model: {type(problem.model).__name__} {problem.model.params()}")
    print(f"  grid: {list(problem.grid.shape)}, largest solved grid {list(size.shape)} = {size.cells:,} cells, "
          f"about {size.bytes / 1e6:,.0f} MB to solve")
    print(f"  solver: {problem.solver} {problem.settings}")
    print(f"  cached: {'yes' if cached else 'no'} ({problem.key})")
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
    from ttr_core.registry import STRICT_ENV, get_registry, strict_plugins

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
    from ttr_core.registry import get_registry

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
