"""Sets from their config form: :func:`set_from_dict`, and occupancy maps as unions of boxes."""

from __future__ import annotations

from typing import Any

from ttr_core.errors import ConfigError
from ttr_core.problem.sets.base import _SET_TYPES, Set
from ttr_core.problem.sets.combinations import Complement, Union
from ttr_core.problem.sets.shapes import Box


def occupancy_boxes(
    map: list[list[Any]], cell_size: float = 1.0, center: tuple[float, float] = (0.0, 0.0),
    dims: tuple[int, int] = (0, 1), inflate: float = 0.0,
) -> Union:
    """The occupied cells of a 2-D occupancy map as a union of boxes (walls of a maze).

    The convention of gymnasium-robotics' mazes: row 0 is the top (largest y), the map is
    centred on ``center``, and a cell holding ``1`` is a wall (any other value, such as
    ``0``, ``"g"`` or ``"r"``, is free).

    Args:
        map: rows of cells, ``H`` lists of ``W`` values.
        cell_size: the side of a cell (gymnasium-robotics' ``maze_size_scaling``).
        center: the map's centre in the plane ``(x, y)``.
        dims: the state axes of ``x`` and ``y``.
        inflate: added to every side of every wall (the robot's radius).

    Example:
        >>> walls = occupancy_boxes([[1, 1], [0, 1]])
        >>> [(b.lower, b.upper) for b in walls.sets]
        [((-1.0, 0.0), (0.0, 1.0)), ((0.0, 0.0), (1.0, 1.0)), ((0.0, -1.0), (1.0, 0.0))]
    """
    height, width = len(map), max(len(row) for row in map)
    boxes = []
    for i, row in enumerate(map):
        for j, cell in enumerate(row):
            if cell == 1 and not isinstance(cell, bool):
                x = center[0] + (j - width / 2) * cell_size
                y = center[1] + (height / 2 - i - 1) * cell_size
                boxes.append(Box(lower=(x - inflate, y - inflate), upper=(x + cell_size + inflate, y + cell_size + inflate),
                                 dims=tuple(dims)))
    if not boxes:
        raise ConfigError("occupancy: the map has no wall (no cell holds 1)", field="map", value=map)
    return Union(tuple(boxes))


def set_from_dict(spec: dict) -> Set:
    """Build a set from its :meth:`Set.to_dict` form (or an ``occupancy`` map, built as a union of boxes).

    Raises:
        ConfigError: on an unknown ``type``.
    """
    kind = spec.get("type")
    if kind == "occupancy":
        return occupancy_boxes(**{k: v for k, v in spec.items() if k != "type"})
    if kind not in _SET_TYPES:
        raise ConfigError(
            f"unknown set type {kind!r}; expected one of {sorted([*_SET_TYPES, 'occupancy'])}", field="type", value=kind
        )
    body = {k: v for k, v in spec.items() if k != "type"}
    if kind in ("union", "intersection"):
        return _SET_TYPES[kind](tuple(set_from_dict(s) for s in body["sets"]))
    if kind == "complement":
        return Complement(set_from_dict(body["set"]))
    return _SET_TYPES[kind](**body)
