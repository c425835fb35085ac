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

__all__ = ["FREE", "FULL", "MIXED", "classify_squares", "quadtree_leaves", "rasterize"]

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


def quadtree_leaves(
    region: BaseGeometry, origin: tuple[float, float], unit: float, shape: tuple[int, int]
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int8]]:
    """Recursive decomposition of a ``rows x cols`` grid of ``unit`` [m] squares.

    Blocks of ``2^k`` units start at the smallest power of two covering the
    grid; FREE and FULL blocks become leaves, MIXED ones split into four until
    they are one unit (then they stay MIXED leaves). Returns each leaf's first
    row, first column and side in units (clipped to the grid) and its class.
    """
    rows, cols = shape
    if region.is_empty:
        return (
            np.zeros(1, np.int64),
            np.zeros(1, np.int64),
            np.array([max(rows, cols)], np.int64),
            np.array([FREE], np.int8),
        )
    shapely.prepare(region)
    level = 0
    while (1 << level) < max(rows, cols):
        level += 1
    ox, oy = origin
    out_i: list[NDArray[np.int64]] = []
    out_j: list[NDArray[np.int64]] = []
    out_size: list[NDArray[np.int64]] = []
    out_cls: list[NDArray[np.int8]] = []
    bi = np.zeros(1, dtype=np.int64)
    bj = np.zeros(1, dtype=np.int64)
    while len(bi):
        size = 1 << level
        keep = (bi * size < rows) & (bj * size < cols)
        bi, bj = bi[keep], bj[keep]
        x0 = ox + bj * size * unit
        y0 = oy + bi * size * unit
        cls = classify_squares(region, x0, y0, np.full(len(bi), size * unit))
        leaf = (cls != MIXED) if level > 0 else np.ones(len(bi), dtype=bool)
        out_i.append(bi[leaf] * size)
        out_j.append(bj[leaf] * size)
        out_size.append(np.full(int(leaf.sum()), size, dtype=np.int64))
        out_cls.append(cls[leaf])
        if level == 0:
            break
        mi, mj = bi[~leaf] * 2, bj[~leaf] * 2
        bi = np.concatenate([mi, mi, mi + 1, mi + 1])
        bj = np.concatenate([mj, mj + 1, mj, mj + 1])
        level -= 1
    return (
        np.concatenate(out_i),
        np.concatenate(out_j),
        np.concatenate(out_size),
        np.concatenate(out_cls),
    )


def rasterize(
    region: BaseGeometry, origin: tuple[float, float], resolution: float, shape: tuple[int, int]
) -> NDArray[np.bool_]:
    """Blocked mask ``(rows, cols)``: cell ``(i, j)`` is ``[x0 + j r, ...] x [y0 + i r, ...]``."""
    blocked = np.zeros(shape, dtype=bool)
    rows_0, cols_0, sizes, classes = quadtree_leaves(region, origin, resolution, shape)
    for i, j, size in zip(
        rows_0[classes != FREE], cols_0[classes != FREE], sizes[classes != FREE], strict=True
    ):
        blocked[i : i + size, j : j + size] = True
    return blocked
