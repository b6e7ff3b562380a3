"""``ttr solve`` and ``ttr check``: solve a config (cached, with a progress bar) or estimate its solve; per-agent configs agent by agent."""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np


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
    from ttr_core.artifact.cache import TTRCache
    from ttr_core.pipeline import TTRProblem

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
    """Run ``command`` once per agent of a ``common`` / ``agents`` config (:mod:`ttr_core.config.agents`), each
    under an ``agent NAME:`` header; None for a config of one system."""
    from ttr_core.config.agents import agent_configs, is_per_agent
    from ttr_core.config.schema import read_yaml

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
    from ttr_core.config.agents import is_per_agent
    from ttr_core.config.schema import read_yaml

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


def _default_note(config: str | dict) -> str:
    """`` (the default ...)`` when the config names no solver."""
    from ttr_core.config.schema import read_yaml

    if "solver" in (config if isinstance(config, dict) else read_yaml(config)):
        return ""
    return " (the default, as the config has no solver section: the fastest and most accurate built-in)"


def _cmd_check(args: argparse.Namespace) -> int:
    done = _per_agent(args, _check_one)
    return done if done is not None else _check_one(args, args.config, args.config)


def _check_one(args: argparse.Namespace, source, label: str) -> int:  # noqa: ANN001
    from ttr_core.artifact.cache import TTRCache
    from ttr_core.pipeline import TTRProblem, load_problem_config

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
