"""The workspace: rectangular bounds, obstacles and the robot's real shape.

Everything here is in workspace coordinates [m]. Obstacles come in three kinds
(polygons, circles, rotated boxes, :mod:`solvers.paths.obstacles`, re-exported
here) or from an occupancy grid (Moving AI characters). A :class:`World`
answers exact distance queries through :mod:`solvers.paths.collision`, which
itself only knows obstacles (no import cycle).

The workspace boundary is a wall: :func:`frame_obstacles` turns the outside of
``bounds`` into four box obstacles, so the robot's body must stay inside.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

from solvers.errors import InvalidInput, TooLarge
from solvers.paths.collision import PlanarDistances
from solvers.paths.obstacles import (
    ARC_SEGMENTS,
    FREE_CHARACTERS,
    Bounds,
    Obstacle,
    box_obstacle,
    circle_obstacle,
    circumscribed_disc,
    frame_obstacles,
    polygon_obstacle,
    safe_buffer,
)

__all__ = [
    "ARC_SEGMENTS",
    "FREE_CHARACTERS",
    "Bounds",
    "Obstacle",
    "OccupancyGrid",
    "Robot",
    "World",
    "box_obstacle",
    "circle_obstacle",
    "circumscribed_disc",
    "frame_obstacles",
    "occupancy_from_rows",
    "polygon_obstacle",
    "safe_buffer",
]


@dataclass(frozen=True)
class OccupancyGrid:
    """A boolean occupancy grid of square cells of side ``resolution`` [m].

    ``blocked[i, j]`` is the cell with centre ``origin + ((j + .5) r, (i + .5) r)``.

    Row ``i`` grows with y (row 0 sits at the origin's y).
    """

    blocked: NDArray[np.bool_]
    resolution: float
    origin: tuple[float, float]

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return (int(self.blocked.shape[0]), int(self.blocked.shape[1]))

    @property
    def bounds(self) -> Bounds:
        """The rectangle the cells cover."""
        rows, cols = self.shape
        ox, oy = self.origin
        return (ox, oy, ox + cols * self.resolution, oy + rows * self.resolution)

    def obstacles(self) -> list[Obstacle]:
        """Blocked cells as boxes: maximal runs along each row, stacked while rows repeat them."""
        r = self.resolution
        ox, oy = self.origin
        padded = np.zeros((self.blocked.shape[0], self.blocked.shape[1] + 2), dtype=np.int8)
        padded[:, 1:-1] = self.blocked
        edges = np.diff(padded, axis=1)
        rows_s, cols_s = np.nonzero(edges == 1)
        _, cols_e = np.nonzero(edges == -1)
        rects: list[tuple[int, int, int, int]] = []  # first row, end row, first col, end col
        active: dict[tuple[int, int], int] = {}  # run of the previous row -> its first row
        previous = -2
        runs = zip(rows_s.tolist(), cols_s.tolist(), cols_e.tolist(), strict=True)
        for i, group in itertools.groupby(runs, key=lambda run: run[0]):
            here = [(j0, j1) for _, j0, j1 in group]
            if i != previous + 1:
                rects += [(first, previous + 1, j0, j1) for (j0, j1), first in active.items()]
                active = {}
            keep = set(here)
            rects += [
                (first, i, j0, j1) for (j0, j1), first in active.items() if (j0, j1) not in keep
            ]
            active = {run: active.get(run, i) for run in here}
            previous = i
        rects += [(first, previous + 1, j0, j1) for (j0, j1), first in active.items()]
        if not rects:
            return []
        box = np.array(rects, dtype=float)
        regions = shapely.box(
            ox + box[:, 2] * r, oy + box[:, 0] * r, ox + box[:, 3] * r, oy + box[:, 1] * r
        )
        return [
            Obstacle("cells", -1, region, cell=(i0, j0))
            for region, (i0, _, j0, _) in zip(regions, rects, strict=True)
        ]


def occupancy_from_rows(
    rows: Sequence[str], resolution: float, origin: Sequence[float], max_cells: int
) -> OccupancyGrid:
    r"""Parse Moving AI rows (``.`` ``G`` ``S`` free, anything else blocked).

    A trailing ``\r`` (CRLF files) is stripped. Rows must all have one length.
    """
    if not rows:
        raise InvalidInput("occupancy.rows is empty", loc=("occupancy", "rows"))
    clean = [row.rstrip("\r\n") for row in rows]
    width = len(clean[0])
    if width == 0:
        raise InvalidInput("occupancy.rows[0] is empty", loc=("occupancy", "rows", 0))
    if len(clean) * width > max_cells:
        raise TooLarge(
            f"occupancy has {len(clean)} x {width} = {len(clean) * width} cells; "
            f"the limit is {max_cells} (max_cells)",
            loc=("occupancy", "rows"),
            extras={"limit": max_cells, "cells": len(clean) * width},
        )
    for i, row in enumerate(clean):
        if len(row) != width:
            raise InvalidInput(
                f"occupancy.rows[{i}] has {len(row)} characters; rows[0] has {width}",
                loc=("occupancy", "rows", i),
            )
    try:
        data = np.frombuffer("".join(clean).encode("ascii"), dtype=np.uint8)
    except UnicodeEncodeError as exc:
        raise InvalidInput(
            "occupancy.rows must be ASCII (Moving AI characters)", loc=("occupancy", "rows")
        ) from exc
    free = np.zeros(256, dtype=bool)
    for ch in FREE_CHARACTERS:
        free[ord(ch)] = True
    blocked = ~free[data].reshape(len(clean), width)
    return OccupancyGrid(blocked, float(resolution), (float(origin[0]), float(origin[1])))


@dataclass(frozen=True)
class Robot:
    """The robot's real shape; its reference point is the shape's centre.

    ``shape``: ``point``; ``circle`` (``radius``); ``rod`` (a segment of
    ``length`` along its heading); ``rectangle`` (``length`` along its heading,
    ``width`` across). ``turns`` is true when the configuration is
    ``(x, y, theta)``; otherwise the heading stays ``heading`` [rad].
    """

    shape: Literal["point", "circle", "rectangle", "rod"]
    radius: float = 0.0
    width: float = 0.0
    length: float = 0.0
    turns: bool = False
    heading: float = 0.0

    @property
    def elongated(self) -> bool:
        """True for a rod or a rectangle: its footprint depends on the heading."""
        return self.shape in ("rod", "rectangle")

    @property
    def reach(self) -> float:
        """Largest distance [m] from the reference point to a point of the robot."""
        if self.shape == "circle":
            return self.radius
        if self.shape == "rod":
            return self.length / 2
        if self.shape == "rectangle":
            return math.hypot(self.length / 2, self.width / 2)
        return 0.0

    def footprint(self, x: float, y: float, theta: float | None = None) -> BaseGeometry:
        """Return the exact shape at a configuration (a circle as its centre, see ``inflation``)."""
        heading = self.heading if theta is None else theta
        if self.shape in ("point", "circle"):
            return Point(x, y)
        c, s = math.cos(heading), math.sin(heading)
        half = self.length / 2
        if self.shape == "rod":
            return LineString([(x - c * half, y - s * half), (x + c * half, y + s * half)])
        hw = self.width / 2
        corners = [(-half, -hw), (half, -hw), (half, hw), (-half, hw)]
        return Polygon([(x + c * u - s * v, y + s * u + c * v) for u, v in corners])

    def footprints(
        self, x: NDArray[np.float64], y: NDArray[np.float64], theta: NDArray[np.float64] | None
    ) -> NDArray[np.object_]:
        """:meth:`footprint` at many configurations at once (shapely's vectorized constructors)."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if self.shape in ("point", "circle"):
            return np.asarray(shapely.points(np.stack([x, y], axis=-1)), dtype=object)
        heading = np.full(x.shape, self.heading) if theta is None else np.asarray(theta, float)
        c, s = np.cos(heading), np.sin(heading)
        half = self.length / 2
        if self.shape == "rod":
            ends = np.stack(
                [
                    np.stack([x - c * half, y - s * half], axis=-1),
                    np.stack([x + c * half, y + s * half], axis=-1),
                ],
                axis=1,
            )
            return np.asarray(shapely.linestrings(ends), dtype=object)
        hw = self.width / 2
        corners = [(-half, -hw), (half, -hw), (half, hw), (-half, hw)]
        ring = np.stack(
            [np.stack([x + c * u - s * v, y + s * u + c * v], axis=-1) for u, v in corners],
            axis=1,
        )
        return np.asarray(shapely.polygons(ring), dtype=object)

    @property
    def inflation(self) -> float:
        """Distance [m] by which :meth:`footprint` must be grown to be the real shape."""
        return self.radius if self.shape == "circle" else 0.0


@dataclass(frozen=True)
class World:
    """Bounds and obstacles; ``occupancy`` is set when the obstacles came from a grid."""

    bounds: Bounds
    obstacles: tuple[Obstacle, ...]
    occupancy: OccupancyGrid | None = None
    frame: tuple[Obstacle, ...] = field(default=())

    @cached_property
    def all_obstacles(self) -> tuple[Obstacle, ...]:
        """Request obstacles (or occupancy runs) followed by the four walls."""
        return self.obstacles + self.frame

    @cached_property
    def distances(self) -> PlanarDistances:
        """Exact distance queries against :attr:`all_obstacles` (built once per world)."""
        return PlanarDistances(self.all_obstacles)

    @classmethod
    def build(
        cls,
        bounds: Bounds,
        obstacles: Sequence[Obstacle],
        occupancy: OccupancyGrid | None = None,
    ) -> World:
        """Assemble a world; checks the bounds and adds the walls."""
        x0, y0, x1, y1 = bounds
        if not (x1 > x0 and y1 > y0):
            raise InvalidInput(
                f"bounds = [{x0}, {y0}, {x1}, {y1}] must satisfy xmin < xmax and ymin < ymax",
                loc=("bounds",),
            )
        margin = max(x1 - x0, y1 - y0)
        return cls(
            bounds=(float(x0), float(y0), float(x1), float(y1)),
            obstacles=tuple(obstacles),
            occupancy=occupancy,
            frame=tuple(frame_obstacles(bounds, margin)),
        )

    def contains(self, point: Sequence[float] | NDArray[np.float64]) -> bool:
        """Tell whether ``(x, y)`` lies in the closed bounds."""
        x0, y0, x1, y1 = self.bounds
        return x0 <= point[0] <= x1 and y0 <= point[1] <= y1
