"""Compiled inner loop of :mod:`solvers.paths.cell_clearance`: pieces against cell squares.

For every chosen sub-piece it measures the exact distance from its whole piece
``a b`` to every blocked cell square in an index window, and keeps each piece's
smallest one and its cell. The distance between a segment and a disjoint
closed square is the least of the distances from the two segment ends to the
square and from the four corners to the segment (disjoint convex polygons are
nearest at a vertex of one of them); a segment that meets the square (slab
clipping) is at distance 0.
"""

from __future__ import annotations

import math

import numpy as np

from solvers._numba import numba

__all__ = ["piece_cell_distances", "warm_up"]


@numba.njit(cache=True, error_model="numpy", inline="always")
def _point_box(
    px: float, py: float, x0: float, y0: float, x1: float, y1: float
) -> float:  # pragma: no cover - jitted
    dx = max(x0 - px, px - x1, 0.0)
    dy = max(y0 - py, py - y1, 0.0)
    return math.hypot(dx, dy)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _point_segment(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:  # pragma: no cover - jitted
    ux = bx - ax
    uy = by - ay
    length2 = ux * ux + uy * uy
    t = 0.0
    if length2 > 0.0:
        t = ((px - ax) * ux + (py - ay) * uy) / length2
        t = min(max(t, 0.0), 1.0)
    return math.hypot(px - (ax + t * ux), py - (ay + t * uy))


@numba.njit(cache=True, error_model="numpy", inline="always")
def _meets(
    ax: float, ay: float, bx: float, by: float, x0: float, y0: float, x1: float, y1: float
) -> bool:  # pragma: no cover - jitted
    """Whether segment ``a b`` meets the closed box (Liang-Barsky clipping)."""
    lo = 0.0
    hi = 1.0
    for axis in range(2):
        a = ax if axis == 0 else ay
        d = (bx - ax) if axis == 0 else (by - ay)
        low = x0 if axis == 0 else y0
        high = x1 if axis == 0 else y1
        if d == 0.0:
            if a < low or a > high:
                return False
            continue
        t0 = (low - a) / d
        t1 = (high - a) / d
        lo = max(lo, min(t0, t1))
        hi = min(hi, max(t0, t1))
    return lo <= hi


@numba.njit(cache=True, error_model="numpy", inline="always")
def _segment_box(
    ax: float, ay: float, bx: float, by: float, x0: float, y0: float, x1: float, y1: float
) -> float:  # pragma: no cover - jitted
    if _meets(ax, ay, bx, by, x0, y0, x1, y1):
        return 0.0
    best = min(_point_box(ax, ay, x0, y0, x1, y1), _point_box(bx, by, x0, y0, x1, y1))
    best = min(best, _point_segment(x0, y0, ax, ay, bx, by))
    best = min(best, _point_segment(x1, y0, ax, ay, bx, by))
    best = min(best, _point_segment(x0, y1, ax, ay, bx, by))
    return min(best, _point_segment(x1, y1, ax, ay, bx, by))


@numba.njit(cache=True, error_model="numpy")
def piece_cell_distances(
    a: np.ndarray,
    b: np.ndarray,
    owner: np.ndarray,
    mid: np.ndarray,
    radius: np.ndarray,
    blocked: np.ndarray,
    ox: float,
    oy: float,
    r: float,
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - jitted
    """Per piece: the least exact distance to a blocked square near its chosen sub-pieces.

    ``owner[s]``, ``mid[s]``, ``radius[s]``: sub-piece ``s``'s piece, midpoint and
    search radius [m]; every blocked square within ``radius[s]`` of ``mid[s]`` is
    measured against the whole piece ``a[owner[s]] b[owner[s]]``. Returns the
    distances (``inf``: none measured) and the cell ``row * cols + col`` (-1).
    """
    rows, cols = blocked.shape
    count = a.shape[0]
    best = np.full(count, np.inf)
    cell = np.full(count, -1, dtype=np.int64)
    for s in range(owner.shape[0]):
        k = owner[s]
        mx, my, rad = mid[s, 0], mid[s, 1], radius[s]
        i_lo = max(0, math.floor((my - rad - oy) / r))
        i_hi = min(rows - 1, math.floor((my + rad - oy) / r))
        j_lo = max(0, math.floor((mx - rad - ox) / r))
        j_hi = min(cols - 1, math.floor((mx + rad - ox) / r))
        for i in range(i_lo, i_hi + 1):
            y0 = oy + i * r
            y1 = oy + (i + 1) * r
            for j in range(j_lo, j_hi + 1):
                if not blocked[i, j]:
                    continue
                x0 = ox + j * r
                x1 = ox + (j + 1) * r
                if _point_box(mx, my, x0, y0, x1, y1) > rad:
                    continue
                d = _segment_box(a[k, 0], a[k, 1], b[k, 0], b[k, 1], x0, y0, x1, y1)
                if d < best[k]:
                    best[k] = d
                    cell[k] = i * cols + j
    return best, cell


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel."""
    pts = np.array([[0.5, 0.5]])
    piece_cell_distances(
        pts, pts + 1.0, np.zeros(1, np.int64), pts, np.ones(1), np.ones((2, 2), np.bool_),
        0.0, 0.0, 1.0,
    )  # fmt: skip
