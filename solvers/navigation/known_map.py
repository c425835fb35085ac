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

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput, TooLarge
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
    counts as free), kept up to date by :meth:`observe` window by window.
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

        A cell reported both ways is blocked (the safe reading). Only the
        window around cells that changed between blocked and not blocked is
        dilated again: with a margin of the dilation's reach plus one cell, the
        window's inner edges are too far to matter, and its edges on the map's
        edge give the walls as the whole-map dilation does.
        """
        flat = self.state.reshape(-1)
        seen = np.concatenate([blocked, free]).astype(np.int64)
        was_blocked = flat[seen] == BLOCKED
        flat[free] = FREE
        flat[blocked] = BLOCKED
        flips = np.unique(seen[was_blocked != (flat[seen] == BLOCKED)])
        if flips.size == 0:
            return flips.astype(np.int64)
        rows, cols = self.shape
        fi, fj = flips // cols, flips % cols
        k = math.ceil(self.reach_cells) + 1
        inner = (
            max(0, int(fi.min()) - k), min(rows, int(fi.max()) + k + 1),
            max(0, int(fj.min()) - k), min(cols, int(fj.max()) + k + 1),
        )  # fmt: skip
        outer = (
            max(0, inner[0] - k - 1), min(rows, inner[1] + k + 1),
            max(0, inner[2] - k - 1), min(cols, inner[3] + k + 1),
        )  # fmt: skip
        window = self.state[outer[0] : outer[1], outer[2] : outer[3]] == BLOCKED
        fresh = ~dilate(window, self.reach_cells)
        a, b = inner[0] - outer[0], inner[2] - outer[2]
        part = fresh[a : a + inner[1] - inner[0], b : b + inner[3] - inner[2]]
        old = self.free[inner[0] : inner[1], inner[2] : inner[3]]
        ci, cj = np.nonzero(part != old)
        self.free[inner[0] : inner[1], inner[2] : inner[3]] = part
        return ((ci + inner[0]) * cols + cj + inner[2]).astype(np.int64)
