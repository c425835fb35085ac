"""Oracles for grid paths that share nothing with the planner.

* :func:`dijkstra_length`: scipy ``csgraph.dijkstra`` on an explicitly built
  graph of the same move rules (octile costs, optional corner cutting).
* :func:`assert_grid_path_clear`: shapely check that no piece of the path
  enters the interior of a blocked cell (the cells rebuilt from the mask).
* :func:`assert_turning_path_clear`: the real shape of a turning robot sampled
  every 2 mm of motion along the path, against the exact obstacles and walls.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from solvers.paths import Robot, World

__all__ = ["assert_grid_path_clear", "assert_turning_path_clear", "dijkstra_length"]


def dijkstra_length(
    free: NDArray[np.bool_],
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    diagonal: bool = True,
    corner_cutting: bool = False,
    costs: NDArray[np.float64] | None = None,
) -> float:
    """Shortest octile length in cells from ``start`` to ``goal`` (``(row, col)``); inf if none.

    With ``costs`` (per cell), a move's length is multiplied by the mean cost of its two cells.
    """
    rows, cols = free.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    heads, tails, weights = [], [], []
    moves = [(0, 1, 1.0), (1, 0, 1.0), (0, -1, 1.0), (-1, 0, 1.0)]
    if diagonal:
        moves += [(a, b, math.sqrt(2.0)) for a in (-1, 1) for b in (-1, 1)]
    for di, dj, w in moves:
        for i in range(rows):
            for j in range(cols):
                ni, nj = i + di, j + dj
                if not (0 <= ni < rows and 0 <= nj < cols) or not (free[i, j] and free[ni, nj]):
                    continue
                if di and dj and not corner_cutting and not (free[ni, j] and free[i, nj]):
                    continue
                heads.append(index[i, j])
                tails.append(index[ni, nj])
                weights.append(w if costs is None else w * (costs[i, j] + costs[ni, nj]) / 2)
    graph = coo_matrix((weights, (heads, tails)), shape=(rows * cols, rows * cols)).tocsr()
    dist = dijkstra(graph, indices=index[start])
    return float(dist[index[goal]])


def assert_grid_path_clear(
    path: NDArray[np.float64],
    blocked: NDArray[np.bool_],
    resolution: float = 1.0,
    origin: tuple[float, float] = (0.0, 0.0),
) -> None:
    """Assert that no straight piece of ``path`` meets a blocked cell's interior."""
    ii, jj = np.nonzero(blocked)
    x0 = origin[0] + jj * resolution
    y0 = origin[1] + ii * resolution
    boxes = shapely.box(x0, y0, x0 + resolution, y0 + resolution)
    tree = shapely.STRtree(boxes)
    pieces = [shapely.LineString([a, b]) for a, b in zip(path[:-1, :2], path[1:, :2], strict=True)]
    pieces = [p if p.length > 0 else shapely.Point(p.coords[0]) for p in pieces]
    hits = tree.query(pieces, predicate="intersects")
    for piece, box in zip(hits[0], hits[1], strict=True):
        assert not shapely.relate_pattern(pieces[piece], boxes[box], "T********"), (
            f"piece {piece} of the path enters blocked cell (row {ii[box]}, col {jj[box]})"
        )


def assert_turning_path_clear(path: NDArray[np.float64], robot: Robot, world: World) -> None:
    """Sample the robot every 2 mm of motion (``|dc| + reach |dtheta|``); no overlap over 1 mm."""
    walls = shapely.box(*world.bounds).exterior
    for a, b in itertools.pairwise(path):
        motion = float(np.hypot(*(b - a)[:2])) + robot.reach * abs(float(b[2] - a[2]))
        for s in np.linspace(0.0, 1.0, max(2, math.ceil(motion / 2e-3))):
            q = a + s * (b - a)
            body = robot.footprint(float(q[0]), float(q[1]), float(q[2]))
            gap = min(
                [body.distance(walls)]
                + [
                    (body.distance(shapely.Point(o.center)) - o.radius)
                    if o.kind == "circle" and o.center is not None and o.radius is not None
                    else (-1.0 if body.intersects(o.region) else body.distance(o.region))
                    for o in world.obstacles
                ]
            )
            assert gap >= -1e-3, (a, b, float(s), gap)
