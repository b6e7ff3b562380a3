"""``ttr info``, ``ttr plot`` and ``ttr cache``: describe a saved TTR, draw its slices, list or clear the cache."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ttr_core.cli.solve import _solve
from ttr_core.errors import TTRError


def _plot_arguments(args: argparse.Namespace, ndim: int) -> tuple[tuple[int, int], int | None, list[float] | None]:
    """``(dims, slice_dim, slices)`` of ``ttr plot``, checked against the grid's ``ndim``.

    Raises:
        ConfigError: naming the option, the value and what it must be.
    """
    from ttr_core.config.numbers import parse_number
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


def _cmd_plot(args: argparse.Namespace) -> int:
    from ttr_core.artifact.plotting import plot_slices
    from ttr_core.pipeline import TTRProblem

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
    from ttr_core.artifact.cache import TEMP_GRACE_S, TTRCache
    from ttr_core.artifact.load import load_ttr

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
    from ttr_core.artifact.base import read_artifact_file
    from ttr_core.artifact.load import load_ttr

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
