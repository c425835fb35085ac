"""What a range sensor sees from the robot's cell on the true map.

``disc``: every cell whose centre is within ``range_cells`` of the robot
cell's centre. ``rays``: those of them in line of sight: the Bresenham line
from the robot's cell to the cell passes only free cells before it (the first
blocked cell on a line is seen, the cells behind it are not).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

__all__ = ["SENSOR_MODELS", "disc_offsets", "sense", "visible"]

SENSOR_MODELS = ("disc", "rays")


@numba.njit(cache=True)
def visible(blocked, ri, rj, ti, tj):  # type: ignore[no-untyped-def]  # pragma: no cover - jitted
    """No blocked cell on the Bresenham line from ``(ri, rj)`` before ``(ti, tj)``."""
    i, j = ri, rj
    di, dj = abs(ti - ri), abs(tj - rj)
    si = 1 if ti > ri else -1
    sj = 1 if tj > rj else -1
    err = di - dj
    while i != ti or j != tj:
        if blocked[i, j] and (i != ri or j != rj):
            return False
        e2 = 2 * err
        if e2 > -dj:
            err -= dj
            i += si
        if e2 < di:
            err += di
            j += sj
    return True


@numba.njit(cache=True)
def _rays(blocked, ri, rj, reach, limit):  # type: ignore[no-untyped-def]  # pragma: no cover - jitted
    """Cells within ``limit`` (squared range) of ``(ri, rj)`` in line of sight, as a window."""
    rows, cols = blocked.shape
    seen = np.zeros((2 * reach + 1, 2 * reach + 1), dtype=np.bool_)
    for ti in range(max(0, ri - reach), min(rows, ri + reach + 1)):
        for tj in range(max(0, rj - reach), min(cols, rj + reach + 1)):
            if (ti - ri) ** 2 + (tj - rj) ** 2 <= limit and visible(blocked, ri, rj, ti, tj):
                seen[ti - ri + reach, tj - rj + reach] = True
    return seen


@numba.njit(cache=True)
def _seen(blocked, seen, ri, rj, reach, limit):  # type: ignore[no-untyped-def]  # pragma: no cover - jitted
    """Flat cells within ``limit`` (squared range) of ``(ri, rj)`` and ``seen``: blocked, free."""
    rows, cols = blocked.shape
    side = 2 * reach + 1
    hit = np.empty(side * side, dtype=np.int64)
    clear = np.empty(side * side, dtype=np.int64)
    nh = nc = 0
    for i in range(max(0, ri - reach), min(rows, ri + reach + 1)):
        for j in range(max(0, rj - reach), min(cols, rj + reach + 1)):
            if (i - ri) ** 2 + (j - rj) ** 2 > limit or not seen[i - ri + reach, j - rj + reach]:
                continue
            if blocked[i, j]:
                hit[nh] = i * cols + j
                nh += 1
            else:
                clear[nc] = i * cols + j
                nc += 1
    return hit[:nh].copy(), clear[:nc].copy()


def disc_offsets(range_cells: float) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Row and column offsets of the cells a sensor of ``range_cells`` covers (row-major)."""
    reach = max(0, math.floor(range_cells + 1e-9))
    d = np.arange(-reach, reach + 1)
    di, dj = np.meshgrid(d, d, indexing="ij")
    inside = di**2 + dj**2 <= range_cells**2 + 1e-9
    return di[inside].astype(np.int64), dj[inside].astype(np.int64)


def sense(
    blocked: NDArray[np.bool_], cell: tuple[int, int], range_cells: float, model: str
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Flat indices of the cells seen blocked and seen free from ``cell`` (row-major order)."""
    reach = max(0, math.floor(range_cells + 1e-9))
    ri, rj = cell
    if model == "rays":
        seen = _rays(blocked, ri, rj, reach, range_cells**2 + 1e-9)
    else:
        seen = np.ones((2 * reach + 1, 2 * reach + 1), dtype=np.bool_)
    return _seen(blocked, seen, ri, rj, reach, range_cells**2 + 1e-9)
