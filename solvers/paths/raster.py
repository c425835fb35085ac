"""Exact classification of axis-aligned squares against a C-obstacle region.

A square is *free* when its interior does not meet the region, *full* when the
region contains it, and *mixed* otherwise. Classifying a grid works top-down
like a quadtree: a block of ``2^k x 2^k`` cells that is free (or full) settles
all its cells with one shapely predicate, and only mixed blocks split, so the
work grows with the obstacles' perimeter, not the number of cells.

A grid cell is blocked iff its open square meets the (closed) C-obstacles:
shapely's ``intersects and not touches``. A cell that only touches an
obstacle stays free: a path through free cell centres keeps a positive
distance from every C-obstacle.
"""

from __future__ import annotations

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

__all__ = ["FREE", "FULL", "MIXED", "classify_squares", "rasterize"]

FREE, MIXED, FULL = 0, 1, 2


def classify_squares(
    region: BaseGeometry,
    x0: NDArray[np.floating],
    y0: NDArray[np.floating],
    side: NDArray[np.floating],
) -> NDArray[np.int8]:
    """Classify squares ``[x0, x0 + side] x [y0, y0 + side]`` as FREE, MIXED or FULL."""
    out = np.full(len(x0), FREE, dtype=np.int8)
    if len(x0) == 0 or region.is_empty:
        return out
    boxes = shapely.box(x0, y0, x0 + side, y0 + side)
    meets = shapely.intersects(region, boxes) & ~shapely.touches(region, boxes)
    idx = np.nonzero(meets)[0]
    full = shapely.contains(region, boxes[idx])
    out[idx] = np.where(full, FULL, MIXED)
    return out


def rasterize(
    region: BaseGeometry, origin: tuple[float, float], resolution: float, shape: tuple[int, int]
) -> NDArray[np.bool_]:
    """Blocked mask ``(rows, cols)``: cell ``(i, j)`` is ``[x0 + j r, ...] x [y0 + i r, ...]``."""
    rows, cols = shape
    blocked = np.zeros(shape, dtype=bool)
    if region.is_empty:
        return blocked
    shapely.prepare(region)
    level = 0
    while (1 << level) < max(rows, cols):
        level += 1
    ox, oy = origin
    # blocks at the coarsest level: (i, j) in units of 2^level cells
    bi = np.zeros(1, dtype=np.int64)
    bj = np.zeros(1, dtype=np.int64)
    while len(bi):
        size = 1 << level
        keep = (bi * size < rows) & (bj * size < cols)
        bi, bj = bi[keep], bj[keep]
        x0 = ox + bj * size * resolution
        y0 = oy + bi * size * resolution
        side = np.full(len(bi), size * resolution)
        cls = classify_squares(region, x0, y0, side)
        for i, j in zip(bi[cls == FULL], bj[cls == FULL], strict=True):
            blocked[i * size : (i + 1) * size, j * size : (j + 1) * size] = True
        mixed = cls == MIXED
        if level == 0:
            blocked[bi[mixed], bj[mixed]] = True
            break
        mi, mj = bi[mixed] * 2, bj[mixed] * 2
        bi = np.concatenate([mi, mi, mi + 1, mi + 1])
        bj = np.concatenate([mj, mj + 1, mj, mj + 1])
        level -= 1
    return blocked
