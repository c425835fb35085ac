"""Wire models of ``POST /v1/paths``: collision-free paths in the plane.

Names follow the contract (``method``, ``bounds``, ``obstacles``, ``occupancy``,
``robot``, ``start``, ``goal``, ``resolution``, ``clearance``, ``connectivity``,
``corner_cutting``, ``debug``, ``strict``). Every number is bounded and every
list capped, so the caps show in the OpenAPI schema.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, get_args

from pydantic import Field, model_validator

from schemas._base import (
    MAX_ABS_VALUE,
    Coordinate,
    Diagnostics,
    ResponseModel,
    StrictModel,
    Verification,
)
from schemas.ros import OccupancyGrid

__all__ = [
    "FIELD_METHODS",
    "MAX_GRID_SIDE",
    "MAX_OBSTACLES",
    "MAX_POLYGON_VERTICES",
    "PATH_METHODS",
    "BoxObstacle",
    "CircleObstacle",
    "Occupancy",
    "PathRequest",
    "PathResponse",
    "PolygonObstacle",
    "RobotSpec",
]

#: Most obstacles in one request.
MAX_OBSTACLES = 1000
#: Most vertices of one polygon obstacle.
MAX_POLYGON_VERTICES = 5000
#: Most rows, and most characters per row, of an occupancy grid.
MAX_GRID_SIDE = 4096

#: The path methods; ``tests/schemas/test_paths_registry.py`` ties this to
#: ``solvers.paths.PATH_METHODS`` (schemas never import solvers).
PathMethodName = Literal[
    "grid", "quadtree", "visibility", "triangulation", "topological", "potential_field"
]
PATH_METHODS: tuple[str, ...] = get_args(PathMethodName)

#: Which methods read each method-specific field (a test ties it to the registry); a
#: request that sets one for another method is refused (422 naming field and method).
FIELD_METHODS: dict[str, tuple[str, ...]] = {
    "resolution": ("grid", "quadtree"),
    "connectivity": ("grid",),
    "corner_cutting": ("grid",),
    "theta_slices": ("grid", "topological"),
    "costs": ("grid",),
    "options": ("triangulation", "potential_field"),
}


def _read_by(field: str) -> str:
    return f" Read by: {', '.join(FIELD_METHODS[field])}; refused for the other methods."


Point2 = Annotated[list[Coordinate], Field(min_length=2, max_length=2)]
"""``[x, y]`` [m]."""
Configuration = Annotated[list[Coordinate], Field(min_length=2, max_length=3)]
"""``[x, y]`` [m], or ``[x, y, theta]`` [m, m, rad] for a robot that turns."""
Size = Annotated[float, Field(ge=1e-9, le=MAX_ABS_VALUE)]
"""A positive length [m], at least 1e-9 m (smaller ones vanish against the coordinates)."""
Length = Annotated[float, Field(ge=0.0, le=MAX_ABS_VALUE)]
#: A cell's traversal cost multiplier (1: a free cell's plain length).
CellCost = Annotated[float, Field(ge=1.0, le=MAX_ABS_VALUE)]
"""A length [m], zero allowed."""
Angle = Annotated[float, Field(ge=-1000.0, le=1000.0)]
"""An angle [rad], counter-clockwise from +x."""


class PolygonObstacle(StrictModel):
    """A simple polygon (convex or not, either orientation); must not cross itself."""

    type: Literal["polygon"]
    vertices: list[Point2] = Field(min_length=3, max_length=MAX_POLYGON_VERTICES)


class CircleObstacle(StrictModel):
    """A disc."""

    type: Literal["circle"]
    center: Point2
    radius: Size


class BoxObstacle(StrictModel):
    """A rectangle of ``size = [w, h]`` about ``center``, turned by ``angle`` [rad]."""

    type: Literal["box"]
    center: Point2
    size: list[Size] = Field(min_length=2, max_length=2)
    angle: Angle = 0.0


ObstacleSpec = Annotated[
    PolygonObstacle | CircleObstacle | BoxObstacle, Field(discriminator="type")
]


class Occupancy(StrictModel):
    """An occupancy grid in Moving AI characters (``.`` ``G`` ``S`` free, others blocked).

    Row ``i``, column ``j`` is the cell with centre
    ``origin + ((j + 0.5) resolution, (i + 0.5) resolution)``: y grows with the row.
    """

    rows: list[Annotated[str, Field(min_length=1, max_length=MAX_GRID_SIDE)]] = Field(
        min_length=1, max_length=MAX_GRID_SIDE
    )
    resolution: Size = 1.0
    origin: Point2 = Field(default_factory=lambda: [0.0, 0.0])


#: the smallest side [m] of a rod or rectangle robot
MIN_ROBOT_SIDE = 1e-9


class RobotSpec(StrictModel):
    """The robot's shape; its reference point is the shape's centre.

    ``point``; ``circle`` (``radius``); ``rod`` (``length``); ``rectangle``
    (``length`` along the heading, ``width`` across). A rod or rectangle
    turns when ``start`` and ``goal`` are ``[x, y, theta]``; otherwise it keeps
    ``heading`` [rad].
    """

    shape: Literal["point", "circle", "rectangle", "rod"] = "point"
    radius: Length = 0.0
    width: Length = 0.0
    length: Length = 0.0
    heading: Angle = 0.0

    @model_validator(mode="after")
    def _dimensions(self) -> RobotSpec:
        if self.shape == "circle" and self.radius <= 0.0:
            raise ValueError(f"robot.radius = {self.radius} must be > 0 for a circle robot")
        sides = [("length", self.length)] if self.shape in ("rod", "rectangle") else []
        if self.shape == "rectangle":
            sides.append(("width", self.width))
        for name, value in sides:
            # a side below 1e-9 m vanishes against the coordinates in double precision (the
            # rod's ends coincide and its distances are undefined): that robot is a point
            if value < MIN_ROBOT_SIDE:
                raise ValueError(
                    f"robot.{name} = {value:g} must be >= {MIN_ROBOT_SIDE:g} m for a "
                    f"{self.shape}; a smaller robot is shape 'point'"
                )
        return self


class PathRequest(StrictModel):
    """``POST /v1/paths``: a collision-free path in the plane."""

    method: PathMethodName = Field(
        description="the path method; the fields marked 'Read by' apply only to the methods "
        "named there (the operation's description lists each method's fields)"
    )
    bounds: list[Coordinate] | None = Field(
        default=None,
        min_length=4,
        max_length=4,
        description="[xmin, ymin, xmax, ymax] [m]; defaults to the occupancy grid's extent",
    )
    obstacles: list[ObstacleSpec] = Field(default_factory=list, max_length=MAX_OBSTACLES)
    occupancy: Occupancy | OccupancyGrid | None = None  # OccupancyGrid: schemas/ros.py
    robot: RobotSpec = Field(default_factory=RobotSpec)
    start: Configuration
    goal: Configuration
    resolution: Size | None = Field(
        default=None,
        description="grid cell size [m] (default: map-dependent)." + _read_by("resolution"),
    )
    clearance: Length = Field(default=0.0, description="required gap to every obstacle [m]")
    connectivity: Literal[4, 8] = Field(
        default=8, description="moves per cell: 4 or 8 (diagonals)." + _read_by("connectivity")
    )
    corner_cutting: bool = Field(
        default=False,
        description="diagonal moves past a blocked side cell." + _read_by("corner_cutting"),
    )
    theta_slices: int = Field(
        default=32,
        ge=4,
        le=360,
        description="heading slices of a turning robot." + _read_by("theta_slices"),
    )
    costs: list[Annotated[list[CellCost], Field(min_length=1, max_length=MAX_GRID_SIDE)]] | None = (
        Field(
            default=None,
            max_length=MAX_GRID_SIDE,
            description="per-cell traversal cost multipliers, one per occupancy cell, rows x cols "
            "in the occupancy's order (row i, column j as in its rows; for a ROS OccupancyGrid "
            "info.height rows of info.width), each finite and >= 1. A move from cell a to a "
            "neighbour b costs its length times (costs[a] + costs[b]) / 2 and the path minimizes "
            "the total (weighted A*, heuristic octile distance x the smallest cost: optimal); "
            "the answer's cost is that total. Needs an occupancy grid, searched at its own "
            "resolution." + _read_by("costs"),
        )
    )
    time_budget: float | None = Field(
        default=None, gt=0.0, le=600.0, description="wall-clock budget [s] (capped by the server)"
    )
    options: dict[str, float | int | bool | str] = Field(
        default_factory=dict,
        max_length=32,
        description="method-specific settings by name (see each method's documentation): "
        "triangulation: shorten (bool, pull the midpoint path taut by the funnel algorithm); "
        "potential_field: influence, attraction, max_step [m or 1], max_iterations, "
        "escape_tries, patience (int), simplify (bool). A setting another method does not "
        "read is refused." + _read_by("options"),
    )
    debug: bool = False
    strict: bool = True

    @model_validator(mode="after")
    def _world(self) -> PathRequest:
        if self.bounds is None and self.occupancy is None:
            raise ValueError("give bounds [xmin, ymin, xmax, ymax], or an occupancy grid")
        if self.occupancy is not None and self.obstacles:
            raise ValueError("give either obstacles or an occupancy grid, not both")
        if len(self.start) != len(self.goal):
            raise ValueError(
                f"start has {len(self.start)} entries and goal {len(self.goal)}; "
                "both are [x, y] or both [x, y, theta]"
            )
        return self


class PathResponse(ResponseModel):
    """A verified path from start to goal."""

    method: str
    path: list[list[float]] = Field(description="[[x, y(, theta)], ...] from start to goal")
    length: float = Field(description="sum of the straight pieces in the plane [m]")
    min_clearance: float = Field(
        description="smallest distance [m] between the robot and any obstacle along the path"
    )
    verification: Verification
    diagnostics: Diagnostics
    cost: float | None = Field(
        default=None,
        description="total weighted cost of a grid path on per-cell costs [m x cost]: each "
        "move's length times the mean cost of its two cells; null without costs",
    )
    debug: dict[str, Any] | None = Field(
        default=None, description="the decomposition (cells, regions, graph edges) for drawing"
    )
