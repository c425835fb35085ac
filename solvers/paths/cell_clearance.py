"""Exact clearance of a polyline against an occupancy grid's blocked cells, in array code.

For a world whose obstacles are the blocked cells of its occupancy grid (and
the walls outside its bounds), the distance from a straight piece to the
obstacles is the smallest distance from the piece to a blocked cell's closed
square, or to the bounds' edges. :func:`grid_clearance` computes the smallest
one over a whole path exactly (to the rounding of a few float operations, as
shapely does), without a spatial query per piece:

1. Each piece ``A B`` of length ``L`` is cut into ``n = ceil(L / r)``
   sub-pieces of half-length ``l <= r / 2`` (``r`` the cell size) with
   midpoints ``m``; the sub-pieces only choose which cells to measure, the
   distances are always those of the whole piece ``A B``.
2. A Euclidean distance transform of the free cells gives, for the cell ``c``
   containing ``m`` (centre ``c0``), the distance ``d_c`` from ``c0`` to the
   nearest blocked cell's centre and that cell. Every point of a blocked square
   lies within ``r / sqrt 2`` of its centre, so every point of the sub-piece is
   at least ``LB = d_c - |m - c0| - l - r / sqrt 2`` from every blocked square
   (a lower bound), and ``m`` is exactly ``UB`` from the transform's cell (an
   upper bound of the path's clearance, it being a distance from a point of the
   path).
3. With ``U`` the smallest ``UB`` over the path (and the wall distances), a
   sub-piece with ``LB > U`` cannot hold the path's minimum. For the others,
   every blocked cell whose square is within ``U + l`` of ``m`` (a window of
   cells around ``m``) is measured exactly against the whole piece: the
   distance between a segment and a disjoint closed square is the smallest of
   the distances from the two segment ends to the square and from the four
   corners to the segment (the nearest pair of two disjoint convex polygons has
   a vertex of one of them); a piece that meets a square has distance 0. This
   loop is compiled (:mod:`solvers.paths._cell_kernel`).

The minimum over the measured pairs is the path's exact clearance to the
cells: the sub-piece holding the true minimum survives step 3 (its ``LB`` is at
most the true minimum, which is at most ``U``) and its nearest square lies in
its window. The distance to the walls of a piece inside the bounds is exact at
its ends (the distance to the outside of a rectangle is concave inside it).

:func:`grid_clearance` answers ``None`` when it does not apply (not an
occupancy world, a robot other than a point or a disc, a point outside the
bounds, too much work) or when a piece touches or enters a blocked cell (the
caller then measures with shapely, which also gives the penetration depth).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy import ndimage

from solvers.paths._cell_kernel import piece_cell_distances
from solvers.paths.collision import PlanarDistances
from solvers.paths.world import OccupancyGrid, Robot, World

__all__ = ["GridClearance", "grid_clearance"]

#: Most sub-pieces measured before giving up (shapely measures instead).
MAX_SUBPIECES = 2_000_000


@dataclass(frozen=True)
class GridClearance:
    """The exact clearance [m] of a path to the obstacles, per piece where it matters.

    ``per_piece[k]`` is exact for the piece holding the minimum and a lower bound
    of piece ``k``'s clearance otherwise (exact wherever it is at most ``bound``);
    ``minimum = per_piece.min()``; ``piece`` the piece that holds it; ``nearest``
    names the obstacle (an occupancy cell or the workspace bounds).
    """

    per_piece: NDArray[np.float64]
    minimum: float
    piece: int
    nearest: str
    bound: float


@dataclass(frozen=True)
class _Cells:
    """What one occupancy world needs for its clearance queries (built once per world)."""

    grid: OccupancyGrid
    distance: NDArray[np.float64]  # centre of cell -> centre of the nearest blocked cell [m]
    nearest: NDArray[np.int64]  # (2, rows, cols): that blocked cell's (row, col)
    any_blocked: bool


_CELLS: weakref.WeakKeyDictionary[PlanarDistances, _Cells | None] = weakref.WeakKeyDictionary()


def _cells_of(world: World) -> _Cells | None:
    """The world's distance transform, if its obstacles are exactly its occupancy's cells."""
    key = world.distances
    if key in _CELLS:
        return _CELLS[key]
    grid = world.occupancy
    cells: _Cells | None = None
    if grid is not None and world.bounds == grid.bounds:
        kinds_ok = all(o.kind == "cells" for o in world.obstacles)
        area = float(np.sum(shapely.area([o.region for o in world.obstacles]))) if kinds_ok else 0
        cell_area = grid.resolution**2
        expected = float(np.count_nonzero(grid.blocked)) * cell_area
        if kinds_ok and abs(area - expected) <= 1e-9 * max(cell_area, expected):
            blocked = grid.blocked
            any_blocked = bool(blocked.any())
            if any_blocked:
                distance, nearest = ndimage.distance_transform_edt(
                    ~blocked, sampling=grid.resolution, return_indices=True
                )
            else:
                distance = np.full(blocked.shape, np.inf)
                nearest = np.zeros((2, *blocked.shape), dtype=np.int64)
            cells = _Cells(grid, np.asarray(distance, float), np.asarray(nearest), any_blocked)
    _CELLS[key] = cells
    return cells


def _point_box(
    px: NDArray[np.float64],
    py: NDArray[np.float64],
    x0: NDArray[np.float64],
    y0: NDArray[np.float64],
    x1: NDArray[np.float64],
    y1: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Distance from points to closed axis-aligned boxes (0 inside), elementwise."""
    dx = np.maximum(np.maximum(x0 - px, px - x1), 0.0)
    dy = np.maximum(np.maximum(y0 - py, py - y1), 0.0)
    return np.hypot(dx, dy)


def _wall_distances(points: NDArray[np.float64], bounds: tuple[float, ...]) -> NDArray[np.float64]:
    x0, y0, x1, y1 = bounds
    return np.minimum.reduce(
        [points[:, 0] - x0, x1 - points[:, 0], points[:, 1] - y0, y1 - points[:, 1]]
    )


def grid_clearance(
    path: NDArray[np.float64], world: World, robot: Robot, *, every_piece: bool = False
) -> GridClearance | None:
    """The path's exact clearance to an occupancy world (see the module docstring), or None.

    ``every_piece``: measure every piece exactly (its own bound ``U``), not only
    the one holding the minimum (a lower bound elsewhere, exact up to ``bound``).
    """
    path = np.asarray(path, dtype=float)
    if robot.shape not in ("point", "circle") or path.ndim != 2 or path.shape[1] != 2:
        return None
    if len(path) < 2 or not np.all(np.isfinite(path)) or world.occupancy is None:
        return None
    x0, y0, x1, y1 = world.bounds
    inside = (path[:, 0] >= x0) & (path[:, 0] <= x1) & (path[:, 1] >= y0) & (path[:, 1] <= y1)
    if not np.all(inside):
        return None
    cells = _cells_of(world)
    if cells is None:
        return None
    walls = _wall_distances(path, world.bounds)
    a, b = path[:-1], path[1:]
    count = len(a)
    wall_piece = np.minimum(walls[:-1], walls[1:])  # exact: concave inside the bounds
    if not cells.any_blocked:
        worst = int(np.argmin(wall_piece))
        bound = float(np.max(wall_piece))
        return GridClearance(
            wall_piece, float(wall_piece[worst]), worst, "the workspace bounds", bound
        )
    grid = cells.grid
    r = grid.resolution
    ox, oy = grid.origin
    rows, cols = grid.shape
    lengths = np.hypot(b[:, 0] - a[:, 0], b[:, 1] - a[:, 1])
    splits = np.maximum(1, np.ceil(lengths / r)).astype(np.int64)
    total = int(splits.sum())
    if total > MAX_SUBPIECES:
        return None
    owner = np.repeat(np.arange(count), splits)
    first = np.cumsum(splits) - splits
    along = (np.arange(total) - first[owner] + 0.5) / splits[owner]
    mid = a[owner] + along[:, None] * (b[owner] - a[owner])
    half = lengths[owner] / (2.0 * splits[owner])
    ci = np.clip(np.floor((mid[:, 1] - oy) / r).astype(np.int64), 0, rows - 1)
    cj = np.clip(np.floor((mid[:, 0] - ox) / r).astype(np.int64), 0, cols - 1)
    # rounding of the midpoints and centres: far below the certificate's tolerance
    slop = 1e-9 * r + 1e-12 * max(float(np.max(np.abs(path))), abs(ox), abs(oy), abs(x1), abs(y1))
    off_centre = np.hypot(mid[:, 0] - (ox + (cj + 0.5) * r), mid[:, 1] - (oy + (ci + 0.5) * r))
    # no point of a sub-piece is nearer than this to a blocked square
    lower = cells.distance[ci, cj] - off_centre - half - r * math.sqrt(0.5) - slop
    ni, nj = cells.nearest[0][ci, cj], cells.nearest[1][ci, cj]
    upper_each = _point_box(
        mid[:, 0], mid[:, 1], ox + nj * r, oy + ni * r, ox + (nj + 1) * r, oy + (ni + 1) * r
    )
    # a distance from a point of the path: the clearance is at most this (per piece, or all)
    upper = wall_piece.copy()
    np.minimum.at(upper, owner, upper_each)
    if not every_piece:
        upper[:] = float(np.min(upper))
    threshold = upper + slop
    keep = np.flatnonzero(lower <= threshold[owner])
    radius = threshold[owner[keep]] + half[keep]
    ends = np.ascontiguousarray(a), np.ascontiguousarray(b)
    chosen = np.ascontiguousarray(mid[keep])
    cell_piece, cell = piece_cell_distances(
        *ends, owner[keep], chosen, radius, grid.blocked, ox, oy, r
    )
    if float(np.min(cell_piece)) <= 0.0:
        return None  # touches or enters a cell: shapely measures the depth
    value = np.minimum(wall_piece, cell_piece)
    # exact where at most the threshold; beyond it only "more than the threshold" is known
    per_piece = np.where(value <= threshold, value, threshold)
    worst = int(np.argmin(per_piece))
    nearest = "the workspace bounds"
    if cell_piece[worst] < wall_piece[worst]:
        row, col = divmod(int(cell[worst]), cols)
        nearest = f"occupancy cell (row {row}, col {col})"
    return GridClearance(
        per_piece, float(per_piece[worst]), worst, nearest, float(np.min(threshold))
    )
