"""``ttr experiment``: run an experiment grid, or draw its figures.

Registered on the ``ttr`` command line through the ``ttr_add_cli_commands`` hook; importing
this module imports neither SB3 nor torch.

    ttr experiment CONFIG [--workers N] [--ray ADDRESS] [--limit K] [--plot] [--retrain-stale]
                                                                     # train what is not done yet
    ttr experiment plot CONFIG                                       # figures and summary.md
"""

from __future__ import annotations

import argparse

from ttr_core.plugins.hookspecs import hookimpl


def _cmd_experiment(args: argparse.Namespace) -> int:
    import importlib.util

    from ttr_core.errors import ConfigError
    from ttr_experiments.config import load_experiment, output_dir

    missing = [m for m in ("stable_baselines3", "torch", "matplotlib") if importlib.util.find_spec(m) is None]
    if missing:
        raise ConfigError(f"`ttr experiment` needs {', '.join(missing)}: pip install \"ttr-shaping[sb3,torch,plot]\"",
                          field="experiment", value=missing)

    if args.target == "plot":
        if args.config is None:
            raise ConfigError("`ttr experiment plot` needs the experiment's CONFIG: ttr experiment plot CONFIG",
                              field="config", value=None)
        from ttr_experiments.figures import plot_experiment

        config = load_experiment(args.config)
        for path in plot_experiment(config, output_dir(config)):
            print(f"wrote {path}")
        return 0
    from ttr_experiments.executors import run_experiment
    from ttr_experiments.figures import curves_markdown, summarize, summary_markdown
    from ttr_experiments.store import read_results

    config = load_experiment(args.target)
    out = run_experiment(config, workers=args.workers, ray_address=args.ray, limit=args.limit,
                         retrain_stale=args.retrain_stale)
    if (out / "results.csv").exists() and (out / "results.csv").stat().st_size > 100:
        rows = read_results(out)
        print("success rate of the deterministic policy at each evaluation (mean over seeds):")
        print(curves_markdown(rows))
        print(summary_markdown(summarize(rows)))
    if args.plot:
        from ttr_experiments.figures import plot_experiment

        for path in plot_experiment(config, out):
            print(f"wrote {path}")
    else:
        print(f"results: {out / 'results.csv'}; figures: ttr experiment plot {args.target}")
    return 0


@hookimpl
def ttr_add_cli_commands(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "experiment", help="train a grid of task x reward x algorithm x seed (resumable), or plot it",
        description="`ttr experiment CONFIG` trains every run not done yet; `ttr experiment plot CONFIG` "
                    "writes the figures and summary.md into the experiment's output folder.",
    )  # fmt: skip
    parser.add_argument("target", help="an experiment YAML file, or 'plot'")
    parser.add_argument("config", nargs="?", default=None, help="with 'plot': the experiment YAML file")
    parser.add_argument("--workers", type=int, default=None, help="parallel runs (default: CPU cores)")
    parser.add_argument("--ray", default=None, metavar="ADDRESS",
                        help="run on Ray: 'auto', 'ray://host:10001', or 'local' for a local Ray instance")
    parser.add_argument("--limit", type=int, default=None, help="run at most this many pending runs")
    parser.add_argument("--plot", action="store_true", help="write the figures and summary.md when done")
    parser.add_argument("--retrain-stale", action="store_true",
                        help="move finished runs trained with other settings than the config's into "
                             "<output>/superseded/ and train them again (without it they stop the experiment)")
    parser.set_defaults(func=_cmd_experiment)
