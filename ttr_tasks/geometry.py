"""Static geometry of the built-in tasks: axis-aligned boxes and the four walls of an arena.

Pure Python: the pybullet worlds and the torch-batched car build on the same boxes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class BoxObstacle:
    """An axis-aligned static box.

    Attributes:
        center: ``(x, y, z)`` of its centre, shape ``(3,)``.
        half_extents: half sizes along x, y, z, shape ``(3,)``.
    """

    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]

    def bounds(self, dims: Sequence[int], inflate: float = 0.0) -> tuple[list[float], list[float]]:
        """Lower and upper corners on ``dims`` (0 = x, 1 = y, 2 = z), grown by ``inflate``."""
        lower = [self.center[d] - self.half_extents[d] - inflate for d in dims]
        upper = [self.center[d] + self.half_extents[d] + inflate for d in dims]
        return lower, upper


def floor_box(lower: Sequence[float], upper: Sequence[float], half_height: float = 0.25) -> BoxObstacle:
    """A box standing on the floor from its ``(x, y)`` corners (0.5 m tall, as the car's walls)."""
    (x0, y0), (x1, y1) = lower, upper
    return BoxObstacle(((x0 + x1) / 2, (y0 + y1) / 2, half_height), ((x1 - x0) / 2, (y1 - y0) / 2, half_height))


def walls(lower: Sequence[float], upper: Sequence[float], thickness: float, height: float,
          plane: str = "xy") -> list[BoxObstacle]:
    """Four walls around the rectangle ``lower``-``upper`` in the ``"xy"`` (or ``"xz"``) plane."""
    (x0, a0), (x1, a1) = lower, upper
    t, h = thickness / 2, height / 2
    cx, ca = (x0 + x1) / 2, (a0 + a1) / 2
    hx, ha = (x1 - x0) / 2 + thickness, (a1 - a0) / 2 + thickness
    if plane == "xy":
        return [
            BoxObstacle((cx, a0 - t, h), (hx, t, h)), BoxObstacle((cx, a1 + t, h), (hx, t, h)),
            BoxObstacle((x0 - t, ca, h), (t, ha, h)), BoxObstacle((x1 + t, ca, h), (t, ha, h)),
        ]  # fmt: skip
    depth = height / 2  # planar world: walls span y in [-depth, depth]
    return [
        BoxObstacle((cx, 0.0, a0 - t), (hx, depth, t)), BoxObstacle((cx, 0.0, a1 + t), (hx, depth, t)),
        BoxObstacle((x0 - t, 0.0, ca), (t, depth, ha)), BoxObstacle((x1 + t, 0.0, ca), (t, depth, ha)),
    ]  # fmt: skip
