"""ROS message shapes accepted on the wire (as their JSON, field names as in ROS).

``nav_msgs/OccupancyGrid``: ``info`` (``nav_msgs/MapMetaData``: ``width``,
``height``, ``resolution``, ``origin`` pose) and ``data`` (int8, row-major from
the origin, ``-1`` unknown, 0..100 occupancy probability), plus waypath's
``threshold``: a cell with ``data >= threshold`` is blocked. Accepted wherever
an ``occupancy`` is; :mod:`service.adapters.ros` converts it to the rows form.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from schemas._base import Coordinate, StrictModel

__all__ = ["MAX_ROS_GRID_CELLS", "MapMetaData", "OccupancyGrid", "RosPoint", "RosPose"]

#: Most cells of a ROS grid (4096 x 4096, the rows form's cap as well).
MAX_ROS_GRID_SIDE = 4096
MAX_ROS_GRID_CELLS = MAX_ROS_GRID_SIDE * MAX_ROS_GRID_SIDE
Int8Cell = Annotated[int, Field(ge=-1, le=100)]


class RosPoint(StrictModel):
    """``geometry_msgs/Point`` [m]."""

    x: Coordinate = 0.0
    y: Coordinate = 0.0
    z: Coordinate = 0.0


class RosQuaternion(StrictModel):
    """``geometry_msgs/Quaternion`` (ROS order ``x, y, z, w``)."""

    x: Annotated[float, Field(ge=-1.0, le=1.0)] = 0.0
    y: Annotated[float, Field(ge=-1.0, le=1.0)] = 0.0
    z: Annotated[float, Field(ge=-1.0, le=1.0)] = 0.0
    w: Annotated[float, Field(ge=-1.0, le=1.0)] = 1.0


class RosPose(StrictModel):
    """``geometry_msgs/Pose`` of the grid's cell (0, 0) corner."""

    position: RosPoint = Field(default_factory=RosPoint)
    orientation: RosQuaternion = Field(default_factory=RosQuaternion)


class MapMetaData(StrictModel):
    """``nav_msgs/MapMetaData``."""

    width: Annotated[int, Field(ge=1, le=MAX_ROS_GRID_SIDE)] = Field(description="cells per row")
    height: Annotated[int, Field(ge=1, le=MAX_ROS_GRID_SIDE)] = Field(description="rows")
    resolution: Annotated[float, Field(ge=1e-9, le=1.0e6)] = Field(description="cell side [m]")
    origin: RosPose = Field(default_factory=RosPose)
    map_load_time: dict[str, Any] | None = Field(default=None, description="ignored")


class OccupancyGrid(StrictModel):
    """A ROS 2 ``nav_msgs/OccupancyGrid`` body, accepted wherever ``occupancy`` is."""

    header: dict[str, Any] | None = Field(default=None, description="ignored")
    info: MapMetaData
    data: Annotated[list[Int8Cell], Field(max_length=MAX_ROS_GRID_CELLS)] = Field(
        description="width x height values, row-major from the origin; -1 unknown, 0..100"
    )
    threshold: Annotated[int, Field(ge=0, le=100)] = Field(
        default=65,
        description="cells with data >= threshold are blocked (map_server's occupied_thresh "
        "0.65); -1 (unknown) is blocked for paths",
    )
