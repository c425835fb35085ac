"""ROS shapes to waypath's own: a ``nav_msgs/OccupancyGrid`` as an ``occupancy`` in rows.

Cell ``data[i * width + j]`` becomes character ``j`` of row ``i``: ``.`` free
(``0 <= data < threshold``), ``@`` blocked (``data >= threshold``), ``?`` unknown
(``-1``, blocked for ``/v1/paths``, unknown for navigation). Both forms put row
``i``, column ``j`` at ``origin + ((j + 0.5) r, (i + 0.5) r)``, so nothing moves.
"""

from __future__ import annotations

import math

import numpy as np

from schemas.paths import Occupancy
from schemas.ros import OccupancyGrid
from solvers.errors import InvalidInput

__all__ = ["as_occupancy", "rows_of"]

_YAW_TOLERANCE = 1e-9


def rows_of(grid: OccupancyGrid, field: str = "occupancy") -> list[str]:
    """The grid's rows in Moving AI characters (``?`` for unknown)."""
    width, height = grid.info.width, grid.info.height
    if len(grid.data) != width * height:
        raise InvalidInput(
            f"{field}.data has {len(grid.data)} values; info.width x info.height = "
            f"{width} x {height} = {width * height}",
            loc=(field, "data"),
        )
    cells = np.asarray(grid.data, dtype=np.int16).reshape(height, width)
    chars = np.where(cells < 0, "?", np.where(cells >= grid.threshold, "@", "."))
    return ["".join(row) for row in chars.tolist()]


def _check_axis_aligned(grid: OccupancyGrid, field: str) -> None:
    q = grid.info.origin.orientation
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    tilted = abs(q.x) > _YAW_TOLERANCE or abs(q.y) > _YAW_TOLERANCE
    if tilted or abs(yaw) > _YAW_TOLERANCE:
        raise InvalidInput(
            f"{field}.info.origin.orientation turns the grid by {yaw:.6g} rad; only grids "
            "aligned with the axes (identity orientation) are accepted",
            loc=(field, "info", "origin", "orientation"),
        )


def as_occupancy(spec: Occupancy | OccupancyGrid, field: str = "occupancy") -> Occupancy:
    """The rows form of either form of ``occupancy`` (``field`` names it in errors)."""
    if isinstance(spec, Occupancy):
        return spec
    _check_axis_aligned(spec, field)
    origin = spec.info.origin.position
    return Occupancy.model_construct(
        rows=rows_of(spec, field), resolution=spec.info.resolution, origin=[origin.x, origin.y]
    )
