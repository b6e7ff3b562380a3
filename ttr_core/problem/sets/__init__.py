"""Goal and obstacle sets as (approximate) signed-distance functions.

A set is negative inside, zero on its boundary and positive outside. Periodic
dimensions of the grid wrap: a Box interval ``[5.9, 0.4]`` on an angle of period
``2 pi`` is the short arc through 0, and a Ball measures angular distance the
short way round. Sets combine with :class:`Union`, :class:`Intersection` and
:class:`Complement` (min, max and negation of the distances).

Example:
    >>> import numpy as np
    >>> from ttr_core.problem.grid import Grid
    >>> grid = Grid((-1, -1), (1, 1), (5, 5))
    >>> disk = Ball(center=(0.0, 0.0), radius=0.5)
    >>> disk.contains(np.array([[0.0, 0.2], [0.9, 0.0]]), grid).tolist()
    [True, False]
"""

from __future__ import annotations

from ttr_core.problem.sets.base import Set
from ttr_core.problem.sets.combinations import Complement, Intersection, Union
from ttr_core.problem.sets.from_dict import occupancy_boxes, set_from_dict
from ttr_core.problem.sets.shapes import Ball, Box

__all__ = ["Ball", "Box", "Complement", "Intersection", "Set", "Union", "occupancy_boxes", "set_from_dict"]
