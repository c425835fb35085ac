"""Exact classification of axis-aligned squares against the C-obstacles.

A square is *free* when its interior meets no C-obstacle, *full* when one
contains it, and *mixed* otherwise. Classifying a grid works top-down
like a quadtree: a block of ``2^k x 2^k`` cells that is free (or full) settles
all its cells with one shapely predicate, and only mixed blocks split, so the
work grows with the obstacles' perimeter, not the number of cells.

A grid cell is blocked iff its open square meets the (closed) C-obstacles:
shapely's ``intersects and not touches``. A cell that only touches an
obstacle stays free: a path through free cell centres keeps a positive
distance from every C-obstacle.

Free space is closed (equality of the clearance is free), and the path uses
cell *centres*: a MIXED cell whose centre lies in no C-obstacle's interior
(outside, or on a boundary) is a free configuration too
(:func:`boundary_centres`; so a passage exactly ``2 (r + clearance)`` wide
whose centreline runs through a row of centres is admitted). Such a cell is
free, but its moves are not all clear:
:func:`clear_moves` keeps a move from or to it only when the straight piece
between the two centres meets no C-obstacle's interior (it may run along a
boundary). Every other move joins two cells whose open squares are free.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

__all__ = [
    "FREE",
    "FULL",
    "MIXED",
    "MOVES",
    "Parts",
    "boundary_centres",
    "classify_squares",
    "clear_moves",
    "pieces_clear",
    "quadtree_leaves",
    "rasterize",
    "rasterize_cells",
]

FREE, MIXED, FULL = 0, 1, 2
#: The lattice moves ``(d_row, d_col)`` in the order of the search's move bits.
MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1))


class Parts:
    """C-obstacle polygons in an STRtree: the region is their union, never formed.

    Squares are classified against the parts one by one (a square's open
    interior meets the union iff it meets one part), so a map of tens of
    thousands of cells never becomes one huge polygon.
    """

    def __init__(self, parts: Sequence[BaseGeometry]) -> None:
        kept = [p for p in parts if not p.is_empty]
        self.parts = np.empty(len(kept), dtype=object)
        self.parts[:] = kept
        shapely.prepare(self.parts)  # exact predicates, faster over the many squares
        self.tree = shapely.STRtree(self.parts)
        self.bounds = shapely.bounds(self.parts).reshape(-1, 4)
        box_area = (self.bounds[:, 2] - self.bounds[:, 0]) * (self.bounds[:, 3] - self.bounds[:, 1])
        # axis-aligned rectangles (occupancy cells, walls): decided from their bounds
        self.rectangle = (shapely.get_num_coordinates(self.parts) == 5) & (
            shapely.area(self.parts) == box_area
        )

    def __len__(self) -> int:
        return len(self.parts)


def classify_squares(
    region: Parts,
    x0: NDArray[np.floating],
    y0: NDArray[np.floating],
    side: NDArray[np.floating],
) -> NDArray[np.int8]:
    """Classify squares ``[x0, x0 + side] x [y0, y0 + side]`` as FREE, MIXED or FULL.

    FULL means one part contains the square (a square covered only by several
    parts together counts as MIXED: it splits further, and a one-cell MIXED
    square is blocked anyway).
    """
    out = np.full(len(x0), FREE, dtype=np.int8)
    if len(x0) == 0 or len(region) == 0:
        return out
    boxes = shapely.box(x0, y0, x0 + side, y0 + side)
    squares, parts = region.tree.query(boxes, predicate="intersects")
    rect = region.rectangle[parts]
    # rectangles: the open square meets the rectangle iff both overlaps have positive length
    sx0, sy0 = x0[squares[rect]], y0[squares[rect]]
    sx1, sy1 = sx0 + side[squares[rect]], sy0 + side[squares[rect]]
    px0, py0, px1, py1 = region.bounds[parts[rect]].T
    inner_rect = (np.minimum(sx1, px1) > np.maximum(sx0, px0)) & (
        np.minimum(sy1, py1) > np.maximum(sy0, py0)
    )
    full_rect = inner_rect & (sx0 >= px0) & (sx1 <= px1) & (sy0 >= py0) & (sy1 <= py1)
    out[squares[rect][inner_rect]] = MIXED
    # other polygons: shapely's predicates
    other_sq, other_parts = squares[~rect], parts[~rect]
    inner = ~shapely.touches(boxes[other_sq], region.parts[other_parts])
    other_sq, other_parts = other_sq[inner], other_parts[inner]
    out[other_sq] = MIXED
    full = shapely.contains(region.parts[other_parts], boxes[other_sq])
    out[other_sq[full]] = FULL
    out[squares[rect][full_rect]] = FULL
    return out


def quadtree_leaves(
    region: Parts,
    origin: tuple[float, float],
    unit: float,
    shape: tuple[int, int],
    check: Callable[[str], None] | None = None,
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int8]]:
    """Recursive decomposition of a ``rows x cols`` grid of ``unit`` [m] squares.

    Blocks of ``2^k`` units start at the smallest power of two covering the
    grid; FREE and FULL blocks become leaves, MIXED ones split into four until
    they are one unit (then they stay MIXED leaves). Returns each leaf's first
    row, first column and side in units (clipped to the grid) and its class.
    ``check(phase)`` runs once per level (the request's time budget).
    """
    rows, cols = shape
    if len(region) == 0:
        return (
            np.zeros(1, np.int64),
            np.zeros(1, np.int64),
            np.array([max(rows, cols)], np.int64),
            np.array([FREE], np.int8),
        )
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
        if check is not None:
            check("classifying cells against the C-obstacles")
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
    region: Parts,
    origin: tuple[float, float],
    resolution: float,
    shape: tuple[int, int],
    check: Callable[[str], None] | None = None,
) -> NDArray[np.bool_]:
    """Blocked mask ``(rows, cols)``: cell ``(i, j)`` is ``[x0 + j r, ...] x [y0 + i r, ...]``."""
    return rasterize_cells(region, origin, resolution, shape, check)[0]


def rasterize_cells(
    region: Parts,
    origin: tuple[float, float],
    resolution: float,
    shape: tuple[int, int],
    check: Callable[[str], None] | None = None,
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """:func:`rasterize`'s blocked mask and the mask of its one-cell MIXED leaves.

    Only a MIXED cell (its square meets a C-obstacle but no one C-obstacle
    contains it) can have its centre on a C-obstacle's boundary.
    """
    blocked = np.zeros(shape, dtype=bool)
    mixed = np.zeros(shape, dtype=bool)
    rows_0, cols_0, sizes, classes = quadtree_leaves(region, origin, resolution, shape, check)
    for i, j, size in zip(
        rows_0[classes != FREE], cols_0[classes != FREE], sizes[classes != FREE], strict=True
    ):
        blocked[i : i + size, j : j + size] = True
    unit = (classes == MIXED) & (sizes == 1)
    mixed[rows_0[unit], cols_0[unit]] = True
    return blocked, mixed


def pieces_clear(
    region: Parts, start: NDArray[np.float64], end: NDArray[np.float64]
) -> NDArray[np.bool_]:
    """Whether each straight piece ``start[k] -> end[k]`` meets no C-obstacle's interior.

    It may touch or run along a C-obstacle's boundary (the closed free space).
    """
    clear = np.ones(start.shape[0], dtype=bool)
    if start.shape[0] == 0 or len(region) == 0:
        return clear
    lines = shapely.linestrings(np.stack([start, end], axis=1))
    same = np.all(start == end, axis=1)
    lines[same] = shapely.points(start[same])
    pieces, parts = region.tree.query(lines, predicate="intersects")
    enters = ~shapely.touches(lines[pieces], region.parts[parts])
    clear[pieces[enters]] = False
    return clear


def boundary_centres(
    region: Parts,
    origin: tuple[float, float],
    resolution: float,
    rows: NDArray[np.int64],
    cols: NDArray[np.int64],
) -> NDArray[np.bool_]:
    """Whether each cell's centre lies in no C-obstacle's interior (a closed-free configuration)."""
    if rows.size == 0 or len(region) == 0:
        return np.zeros(rows.size, dtype=bool)
    centres = np.column_stack(
        [origin[0] + (cols + 0.5) * resolution, origin[1] + (rows + 0.5) * resolution]
    )
    points = shapely.points(centres)
    on = np.ones(rows.size, dtype=bool)
    on[region.tree.query(points, predicate="within")[0]] = False
    return on


def clear_moves(
    region: Parts,
    origin: tuple[float, float],
    resolution: float,
    free: NDArray[np.bool_],
    boundary: NDArray[np.bool_],
    base: NDArray[np.uint8],
) -> NDArray[np.uint8]:
    """``base`` (the move bits of ``free``) without the moves of ``boundary`` cells that enter.

    ``free`` and ``boundary`` are ``(rows, cols)``; a move from or to a
    boundary cell keeps its bit only when :func:`pieces_clear` proves it.
    """
    out = base.copy()
    rows, cols = free.shape
    bi, bj = np.nonzero(boundary)
    if bi.size == 0:
        return out
    opposite = (1, 0, 3, 2, 7, 6, 5, 4)
    for m, (di, dj) in enumerate(MOVES):
        # both directions of every move that has a boundary cell at one end
        for si, sj in ((bi, bj), (bi - di, bj - dj)):
            ok = (si >= 0) & (si < rows) & (sj >= 0) & (sj < cols)
            si, sj = si[ok], sj[ok]
            has = (out[si, sj] >> m) & 1 == 1
            si, sj = si[has], sj[has]
            if si.size == 0:
                continue
            ti, tj = si + di, sj + dj
            a = np.column_stack([origin[0] + (sj + 0.5) * resolution,
                                 origin[1] + (si + 0.5) * resolution])  # fmt: skip
            b = np.column_stack([origin[0] + (tj + 0.5) * resolution,
                                 origin[1] + (ti + 0.5) * resolution])  # fmt: skip
            blocked = ~pieces_clear(region, a, b)
            out[si[blocked], sj[blocked]] &= np.uint8(~(1 << m) & 0xFF)
            out[ti[blocked], tj[blocked]] &= np.uint8(~(1 << opposite[m]) & 0xFF)
    return out
