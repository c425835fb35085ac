"""Obstacles in the workspace: exact descriptions and the polygons that contain them.

Each :class:`Obstacle` keeps its *exact* description (a circle is a centre and a
radius, never only a polygon) so that clearances measured by
:mod:`solvers.paths.collision` are exact; ``region`` is a shapely polygon that
*contains* the obstacle (for circles a circumscribed polygon), which is what the
configuration space grows, so every approximation errs on the safe side.
:func:`safe_buffer` grows a polygon by a distance: straight edges by exactly
that distance, rounded corners by polygons that circumscribe the true arcs
(:func:`corner_caps`); a circle obstacle becomes :func:`circumscribed_disc`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from solvers.errors import InvalidInput
from solvers.paths.growth import ARC_SEGMENTS, safe_buffer

__all__ = [
    "ARC_SEGMENTS",
    "FREE_CHARACTERS",
    "Bounds",
    "Obstacle",
    "ObstacleKind",
    "box_obstacle",
    "circle_obstacle",
    "circumscribed_disc",
    "frame_obstacles",
    "polygon_obstacle",
    "safe_buffer",
]

#: Moving AI characters of passable cells; every other character is blocked.
FREE_CHARACTERS = frozenset(".GS")

Bounds = tuple[float, float, float, float]
"""``(xmin, ymin, xmax, ymax)`` [m]."""

ObstacleKind = Literal["polygon", "circle", "box", "cells", "bounds"]


def _inflate(distance: float) -> float:
    """Buffer distance whose polygonal arcs lie *outside* the true circle of ``distance``.

    Shapely puts the arc vertices on the circle, so its chords cut inside by
    ``d (1 - cos(pi / (4 q)))``; buffering by ``d / cos(pi / (4 q))`` makes every
    chord at least ``d`` away from the centre.
    """
    return distance / math.cos(math.pi / (4 * ARC_SEGMENTS))


def circumscribed_disc(center: Sequence[float], radius: float) -> Polygon:
    """Return a polygon containing the disc of ``radius`` [m] about ``center``."""
    return Polygon(Point(center[0], center[1]).buffer(_inflate(radius), quad_segs=ARC_SEGMENTS))


@dataclass(frozen=True)
class Obstacle:
    """One obstacle: its exact shape and a polygon region containing it.

    ``index`` is the position in the request's ``obstacles`` list (``-1`` for the
    workspace frame and for occupancy cells, whose ``index`` is ``-1`` too and
    whose ``cell`` names the first cell of the run). For ``kind == "circle"``,
    ``center`` and ``radius`` are the exact shape and ``region`` circumscribes it;
    for every other kind ``region`` is the exact shape.
    """

    kind: ObstacleKind
    index: int
    region: Polygon
    center: tuple[float, float] | None = None
    radius: float | None = None
    cell: tuple[int, int] | None = None

    def distance(self, geometry: BaseGeometry) -> float:
        """Exact planar distance [m] from ``geometry`` to this obstacle (0 if they meet)."""
        if self.kind == "circle":
            assert self.center is not None and self.radius is not None
            return max(0.0, float(geometry.distance(Point(self.center))) - self.radius)
        return float(geometry.distance(self.region))

    @property
    def label(self) -> str:
        """Human name used in messages: ``obstacles[3]``, ``occupancy cell (4, 7)``, ``bounds``."""
        if self.kind == "bounds":
            return "the workspace bounds"
        if self.kind == "cells" and self.cell is not None:
            return f"occupancy cell (row {self.cell[0]}, col {self.cell[1]})"
        return f"obstacles[{self.index}]"


def polygon_obstacle(vertices: NDArray[np.float64], index: int) -> Obstacle:
    """Build a polygon obstacle from its vertices (either orientation, convex or not).

    Raises :class:`InvalidInput` (``loc = ("obstacles", index, "vertices")``) for
    fewer than three distinct vertices, zero area or a self-intersecting ring.
    """
    loc = ("obstacles", index, "vertices")
    pts = np.asarray(vertices, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise InvalidInput(
            f"obstacles[{index}].vertices has {pts.shape[0]} points; a polygon needs at least 3",
            loc=loc,
        )
    if np.allclose(pts[0], pts[-1]) and pts.shape[0] > 3:
        pts = pts[:-1]
    polygon = Polygon(pts)
    if not polygon.is_valid:
        reason = shapely.is_valid_reason(polygon)
        raise InvalidInput(
            f"obstacles[{index}] is not a simple polygon ({reason}); "
            "vertices must form a ring that does not cross itself",
            loc=loc,
        )
    if polygon.area <= 0.0:
        raise InvalidInput(f"obstacles[{index}] has zero area", loc=loc)
    return Obstacle("polygon", index, shapely.normalize(polygon))


def circle_obstacle(center: Sequence[float], radius: float, index: int) -> Obstacle:
    """Build a disc obstacle; ``region`` is a circumscribed polygon."""
    if not radius > 0.0:
        raise InvalidInput(
            f"obstacles[{index}].radius = {radius} must be positive", loc=("obstacles", index)
        )
    c = (float(center[0]), float(center[1]))
    return Obstacle("circle", index, circumscribed_disc(c, radius), center=c, radius=float(radius))


def box_obstacle(
    center: Sequence[float], size: Sequence[float], angle: float, index: int
) -> Obstacle:
    """Build a rectangle of ``size = (w, h)`` [m] about ``center``, turned ``angle`` [rad] CCW."""
    w, h = float(size[0]), float(size[1])
    if not (w > 0.0 and h > 0.0):
        raise InvalidInput(
            f"obstacles[{index}].size = [{w}, {h}] must be positive", loc=("obstacles", index)
        )
    c, s = math.cos(angle), math.sin(angle)
    corners = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
    pts = [(center[0] + c * x - s * y, center[1] + s * x + c * y) for x, y in corners]
    return Obstacle("box", index, Polygon(pts))


def frame_obstacles(bounds: Bounds, margin: float) -> list[Obstacle]:
    """Four boxes of thickness ``margin`` [m] just outside ``bounds``: the walls."""
    x0, y0, x1, y1 = bounds
    m = margin
    boxes = [
        shapely.box(x0 - m, y0 - m, x1 + m, y0),
        shapely.box(x0 - m, y1, x1 + m, y1 + m),
        shapely.box(x0 - m, y0, x0, y1),
        shapely.box(x1, y0, x1 + m, y1),
    ]
    return [Obstacle("bounds", -1, Polygon(b)) for b in boxes]
