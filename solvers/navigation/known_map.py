"""What the robot knows of a grid: unknown, free or blocked cells, and its lattice.

Cell ``(i, j)`` has centre ``origin + ((j + 1/2) r, (i + 1/2) r)`` as in
``/v1/paths`` occupancy grids. The planning lattice follows the freespace
assumption: a cell is free unless a *known* blocked cell (or the map's edge)
comes closer than the robot's radius, the grid method's exact dilation
(:func:`solvers.paths.methods.grid.dilate_occupancy`, reused). Octile lengths of
lattice paths are counted as ``straight + sqrt 2 diagonal`` moves, so two
lengths compare exactly as integer pairs.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput, TooLarge
from solvers.navigation._step import observe_cells
from solvers.paths.methods.grid import dilate_occupancy
from solvers.paths.world import occupancy_from_rows

__all__ = [
    "BLOCKED",
    "FREE",
    "UNKNOWN",
    "KnownMap",
    "dilate",
    "grid_states",
    "move_counts",
    "octile_length",
]

UNKNOWN, FREE, BLOCKED = 0, 1, 2


def dilate(blocked: NDArray[np.bool_], reach_cells: float) -> NDArray[np.bool_]:
    """Lattice cells a robot of radius ``reach_cells`` [cells] cannot occupy."""
    return dilate_occupancy(blocked, reach_cells)


def grid_states(
    rows: list[str] | int, cols: int | None, unknown: bool, max_cells: int, loc: tuple[str, ...]
) -> NDArray[np.uint8]:
    """Cell states of a grid in Moving AI characters with ``?`` unknown.

    ``unknown`` makes every cell unknown; ``rows`` may then be a count with ``cols``.
    """
    if isinstance(rows, int):
        shape = (rows, int(cols or 0))
        if shape[0] * shape[1] > max_cells:
            raise TooLarge(
                f"{'.'.join(loc)} has {shape[0]} x {shape[1]} = {shape[0] * shape[1]} cells; "
                f"the limit is {max_cells}",
                loc=loc,
                extras={"limit": max_cells, "cells": shape[0] * shape[1]},
            )
        return np.full(shape, UNKNOWN, dtype=np.uint8)
    try:
        grid = occupancy_from_rows(rows, 1.0, (0.0, 0.0), max_cells)
    except (InvalidInput, TooLarge) as exc:  # name this request's field, not /v1/paths'
        exc.loc = (*loc, *exc.loc[1:])
        exc.errors = [(exc.loc, exc.detail.replace("occupancy", loc[0], 1))]
        exc.detail = exc.errors[0][1]
        raise
    state = np.where(grid.blocked, BLOCKED, FREE).astype(np.uint8)
    if unknown:
        state[:] = UNKNOWN
        return state
    text = np.frombuffer("".join(r.rstrip("\r\n") for r in rows).encode("ascii"), dtype=np.uint8)
    state.reshape(-1)[text == ord("?")] = UNKNOWN
    return state


def move_counts(cells: NDArray[np.int64]) -> tuple[int, int]:
    """``(straight, diagonal)`` moves of a walk of ``(N, 2)`` cells ``(row, col)``."""
    if len(cells) < 2:
        return 0, 0
    steps = np.abs(np.diff(cells, axis=0)).sum(axis=1)
    return int(np.count_nonzero(steps == 1)), int(np.count_nonzero(steps == 2))


def octile_length(counts: tuple[int, int], resolution: float) -> float:
    """Length [m] of a walk with ``counts = (straight, diagonal)`` moves."""
    return (counts[0] + math.sqrt(2.0) * counts[1]) * resolution


class KnownMap:
    """Cell states (``UNKNOWN``, ``FREE``, ``BLOCKED``) and the robot's reach [cells].

    ``free`` is the planning lattice under the freespace assumption (unknown
    counts as free), kept up to date by :meth:`observe` cell by cell.
    """

    def __init__(
        self,
        state: NDArray[np.uint8],
        resolution: float,
        origin: tuple[float, float],
        reach_cells: float,
    ) -> None:
        self.state = state
        self.resolution = resolution
        self.origin = origin
        self.reach_cells = reach_cells
        self.free = ~dilate(state == BLOCKED, reach_cells)
        rows, cols = state.shape
        # the dilation's structuring element and walls (dilate_occupancy's, as offsets)
        self.frozen = bool(reach_cells > max(rows, cols))  # all blocked, whatever is seen
        if reach_cells <= 0.0 or self.frozen:
            self.oi = self.oj = np.zeros(1, dtype=np.int64)
        else:
            k = math.ceil(reach_cells) + 1
            gap = np.maximum(np.abs(np.arange(-k, k + 1)) - 1, 0)
            oi, oj = np.nonzero(np.hypot(gap[:, None], gap[None, :]) < reach_cells)
            self.oi, self.oj = (oi - k).astype(np.int64), (oj - k).astype(np.int64)
        self.wall_i = np.minimum(np.arange(rows), np.arange(rows)[::-1]) < reach_cells
        self.wall_j = np.minimum(np.arange(cols), np.arange(cols)[::-1]) < reach_cells
        self._work: tuple[NDArray[np.int64], NDArray[np.bool_], NDArray[np.bool_]] | None = None

    def kernel_args(self) -> tuple[Any, ...]:
        """The arguments of :func:`._step.observe_cells` beyond the cells seen.

        Flat states and lattice (views), the structuring element, the walls
        and map-sized work arrays (changed, was, mark: made once, reused).
        """
        if self._work is None:
            n = self.state.size
            self._work = (
                np.empty(n, dtype=np.int64),
                np.empty(n, dtype=np.bool_),
                np.zeros(n, dtype=np.bool_),
            )
        return (
            self.state.reshape(-1), self.free.reshape(-1), self.oi, self.oj,
            self.wall_i, self.wall_j, self.frozen, *self._work,
        )  # fmt: skip

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        rows, cols = self.state.shape
        return int(rows), int(cols)

    def centres(self, cells: NDArray[np.int64]) -> NDArray[np.float64]:
        """Centres [m] of ``(N, 2)`` cells ``(row, col)`` as ``(N, 2)`` points ``(x, y)``."""
        r = self.resolution
        xs = self.origin[0] + (cells[:, 1] + 0.5) * r
        ys = self.origin[1] + (cells[:, 0] + 0.5) * r
        return np.column_stack([xs, ys])

    def cell_of(self, point: tuple[float, float], loc: tuple[str | int, ...]) -> tuple[int, int]:
        """The cell containing ``point``; :class:`InvalidInput` when it is off the grid."""
        rows, cols = self.shape
        j = math.floor((point[0] - self.origin[0]) / self.resolution)
        i = math.floor((point[1] - self.origin[1]) / self.resolution)
        if not (0 <= i < rows and 0 <= j < cols):
            x0, y0 = self.origin
            raise InvalidInput(
                f"{'.'.join(map(str, loc))} = [{point[0]:g}, {point[1]:g}] is off the "
                f"{rows} x {cols} grid [{x0:g}, {y0:g}, {x0 + cols * self.resolution:g}, "
                f"{y0 + rows * self.resolution:g}]",
                loc=loc,
            )
        return int(i), int(j)

    def observe(self, blocked: NDArray[np.int64], free: NDArray[np.int64]) -> NDArray[np.int64]:
        """Record cells seen blocked and free (flat indices); return the changed lattice cells.

        A cell reported both ways is blocked (the safe reading). The lattice is
        updated around the cells that changed between blocked and not blocked
        only (:func:`._step.observe_cells`, compiled); the changed cells come
        in row-major order.
        """
        rows, cols = self.shape
        cells = np.concatenate([free, blocked]).astype(np.int64)
        flags = np.zeros(cells.size, dtype=np.bool_)
        flags[free.size :] = True
        state, lattice, oi, oj, wall_i, wall_j, frozen, changed, was, mark = self.kernel_args()
        count = observe_cells(
            state, lattice, rows, cols, cells, flags, oi, oj, wall_i, wall_j, frozen,
            changed, was, mark,
        )  # fmt: skip
        return np.array(changed[:count])
