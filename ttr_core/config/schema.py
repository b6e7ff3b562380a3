"""YAML configuration of a TTR problem, validated with pydantic.

A config names a model plugin and its parameters, a grid, a goal, optional
obstacles and a solver with settings. Numbers may be written as arithmetic on
``pi``, ``e`` and ``tau`` (``"2*pi"``, ``"-pi/4"``; :mod:`ttr_core.config.numbers`); nothing else is evaluated.
Every validation error is re-raised as one :class:`~ttr_core.errors.ConfigError`
naming the field path and the rejected value.

Example:
    >>> cfg = load_config({
    ...     "model": {"name": "dubins"},
    ...     "grid": {"lower": [-5, -5, 0], "upper": [5, 5, "2*pi"], "shape": [11, 11, 8], "periodic": [2]},
    ...     "goal": {"type": "ball", "center": [0, 0], "radius": 0.5, "dims": [0, 1]},
    ... })
    >>> round(cfg.grid.upper[2], 4)
    6.2832
"""

from __future__ import annotations

import os
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    model_validator,
)

from ttr_core.config.numbers import parse_number
from ttr_core.config.yaml_reader import read_yaml  # noqa: F401 (re-exported)
from ttr_core.config.yaml_reader import short_repr as _short
from ttr_core.errors import ConfigError
from ttr_core.problem.grid import Grid

Number = Annotated[float, BeforeValidator(parse_number)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _distinct_axes(dims: list[int]) -> list[int]:
    """A set's ``dims``: state axes, each at most once, none negative (``-1`` would silently mean the last)."""
    if any(d < 0 for d in dims) or len(set(dims)) != len(dims):
        raise ValueError(f"dims {dims} must be distinct state axes 0, 1, ... (no negative or repeated index)")
    return dims


Axes = Annotated[list[int], AfterValidator(_distinct_axes)]


class BoxSpec(_Strict):
    """``{type: box, lower: [...], upper: [...], dims: [...]}``."""

    type: Literal["box"]
    lower: list[Number]
    upper: list[Number]
    dims: Axes = []


class BallSpec(_Strict):
    """``{type: ball, center: [...], radius: r, dims: [...]}`` (a cylinder if dims is partial)."""

    type: Literal["ball"]
    center: list[Number]
    radius: Annotated[Number, Field(gt=0)]
    dims: Axes = []


class OccupancySpec(_Strict):
    """``{type: occupancy, map: [[1, 1, 1], [1, 0, 1], ...], cell_size: 1, center: [0, 0]}``: the cells
    holding 1 as walls (gymnasium-robotics' maze maps), see :func:`~ttr_core.problem.sets.occupancy_boxes`."""

    type: Literal["occupancy"]
    map: list[list[int | str]]
    cell_size: Annotated[Number, Field(gt=0)] = 1.0
    center: Annotated[list[Number], Field(min_length=2, max_length=2)] = [0.0, 0.0]
    dims: Annotated[Axes, Field(min_length=2, max_length=2)] = [0, 1]
    inflate: Annotated[Number, Field(ge=0)] = 0.0

    @model_validator(mode="after")
    def _rectangular(self) -> OccupancySpec:
        if not self.map or not self.map[0]:
            raise ValueError("the occupancy map is empty; give rows of cells, 1 for a wall")
        widths = {len(row) for row in self.map}
        if len(widths) > 1:
            short = next(i for i, row in enumerate(self.map) if len(row) != len(self.map[0]))
            raise ValueError(f"the occupancy map is ragged: row 0 has {len(self.map[0])} cells, row {short} "
                             f"{len(self.map[short])}; every row needs the same number")
        if not any(cell == 1 and not isinstance(cell, bool) for row in self.map for cell in row):
            raise ValueError("the occupancy map has no wall (no cell holds 1); leave the obstacle out instead")
        return self


class UnionSpec(_Strict):
    """``{type: union, sets: [...]}``."""

    type: Literal["union"]
    sets: list[SetSpec]


class IntersectionSpec(_Strict):
    """``{type: intersection, sets: [...]}``."""

    type: Literal["intersection"]
    sets: list[SetSpec]


class ComplementSpec(_Strict):
    """``{type: complement, set: {...}}``."""

    type: Literal["complement"]
    set: SetSpec


SetSpec = Annotated[BoxSpec | BallSpec | OccupancySpec | UnionSpec | IntersectionSpec | ComplementSpec, Field(discriminator="type")]
for _spec in (UnionSpec, IntersectionSpec, ComplementSpec):
    _spec.model_rebuild()


class ModelSpec(_Strict):
    """The approximate model: a registered plugin name and its parameters."""

    name: str
    params: dict[str, Any] = {}
    decomposition: Literal["default"] | list[list[int]] | None = None
    """None solves the full model; ``"default"`` uses the model's own split
    (``default_subsystems``); a list gives the state dimensions of each subsystem."""


class GridSpec(_Strict):
    """Grid bounds, points per dimension and periodic dimensions."""

    lower: list[Number]
    upper: list[Number]
    shape: list[int]
    periodic: list[int] = []

    @model_validator(mode="after")
    def _valid_grid(self) -> GridSpec:
        Grid(self.lower, self.upper, self.shape, self.periodic)  # raises InvalidGridError (a ValueError)
        return self

    def build(self) -> Grid:
        """The :class:`~ttr_core.problem.grid.Grid`."""
        return Grid(tuple(self.lower), tuple(self.upper), tuple(self.shape), tuple(self.periodic))


class SolverSpec(_Strict):
    """Solver plugin name and its settings; without a ``solver`` section a config gets
    ``semi_lagrangian``, the fastest and most accurate built-in (docs/solvers.md)."""

    name: str = "semi_lagrangian"
    settings: dict[str, Any] = {}


class TTRConfig(_Strict):
    """A complete TTR problem: model, grid, goal, obstacles, solver."""

    model: ModelSpec
    grid: GridSpec
    goal: SetSpec
    obstacles: list[SetSpec] | None = None
    solver: SolverSpec = SolverSpec()


def format_validation_error(exc: ValidationError, source: str) -> ConfigError:
    """One :class:`ConfigError` listing every failing field path with its value."""
    lines, first = [], None
    for err in exc.errors():
        loc = ".".join(str(p) for p in err["loc"]) or "(top level)"
        first = first or (loc, err.get("input"))
        lines.append(f"  {loc}: {err['msg']} (got {_short(err.get('input'))})")
        if len(lines) == 10:  # the first ten failures are enough to act on
            lines.append(f"  ... and {len(exc.errors()) - 10} more")
            break
    message = f"invalid config {source}:\n" + "\n".join(lines)
    return ConfigError(message, field=first[0] if first else None, value=first[1] if first else None)


def load_config(source: str | os.PathLike | dict | BaseModel, schema: type[BaseModel] = TTRConfig) -> Any:
    """Validate a config given as a YAML path, a dict or an already-built model.

    Relative ``"./..."`` paths inside are not resolved here; adapters do that.

    Raises:
        ConfigError: naming the field path and the bad value.
    """
    if isinstance(source, schema):
        return source
    if isinstance(source, BaseModel):
        source = source.model_dump()
    label = "mapping" if isinstance(source, dict) else str(source)
    data = source if isinstance(source, dict) else read_yaml(source)
    try:
        return schema.model_validate(data)
    except ValidationError as exc:
        raise format_validation_error(exc, label) from None
    except ConfigError:
        raise
    except Exception as exc:  # noqa: BLE001 - a plugin schema's validator that raises something else
        frame = exc.__traceback__
        while frame.tb_next is not None:  # the validator itself: where the plugin's code raised
            frame = frame.tb_next
        where = f"{frame.tb_frame.f_globals.get('__name__', '?')}.{frame.tb_frame.f_code.co_qualname}"
        raise ConfigError(f"invalid config {label}: the config validator {where} raised "
                          f"{type(exc).__name__}: {str(exc)[:200]}", value=label) from None
