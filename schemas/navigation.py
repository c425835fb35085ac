"""Wire models of ``/v1/navigation``: grids discovered while the robot moves.

Names follow the contract (``occupancy`` with ``?`` for unknown cells or
``{"rows", "unknown": true}``, ``robot``, ``start``, ``goal``, ``sensor``
``{range, model}``, observations ``{blocked, free, position?}``, simulate's
``truth``, ``planner``, ``compare``; answers ``id``, ``path``, ``length``,
``travelled``, ``optimal_length``, ``replans``, ``expansions``,
``verification``).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from schemas._base import Diagnostics, ResponseModel, StrictModel, Verification
from schemas.paths import MAX_GRID_SIDE, Length, Point2, Size
from schemas.ros import OccupancyGrid

__all__ = [
    "MAX_OBSERVED_CELLS",
    "NavigationCreate",
    "NavigationDiagnostics",
    "NavigationGrid",
    "NavigationObservations",
    "NavigationResponse",
    "NavigationRobot",
    "NavigationSession",
    "PlannerRun",
    "SensorSpec",
    "SimulationRequest",
    "SimulationResponse",
]

#: Most cells in one observations body (blocked plus free).
MAX_OBSERVED_CELLS = 100_000


class NavigationGrid(StrictModel):
    """A grid in Moving AI characters, with ``?`` for a cell not known yet.

    ``.`` ``G`` ``S`` free, ``?`` unknown, anything else blocked; row ``i``,
    column ``j`` is the cell with centre ``origin + ((j + 0.5) resolution,
    (i + 0.5) resolution)``. ``unknown: true`` makes every cell unknown (the
    rows then give only the size); so does ``rows`` as a count with ``cols``.
    """

    rows: list[Annotated[str, Field(min_length=1, max_length=MAX_GRID_SIDE)]] | int = Field(
        description="Moving AI rows, or the number of rows of an all-unknown grid"
    )
    cols: int | None = Field(
        default=None, ge=1, le=MAX_GRID_SIDE, description="columns when `rows` is a count"
    )
    unknown: bool = Field(default=False, description="every cell unknown at the start")
    resolution: Size = 1.0
    origin: Point2 = Field(default_factory=lambda: [0.0, 0.0])

    @model_validator(mode="after")
    def _size(self) -> NavigationGrid:
        if isinstance(self.rows, int):
            if not 1 <= self.rows <= MAX_GRID_SIDE:
                raise ValueError(f"rows = {self.rows} must be in [1, {MAX_GRID_SIDE}]")
            if self.cols is None or not self.unknown:
                raise ValueError("rows as a count needs cols and unknown: true")
        elif self.cols is not None:
            raise ValueError("cols goes with rows as a count, not with rows as strings")
        elif not self.rows:
            raise ValueError("rows must not be empty")
        return self


class NavigationRobot(StrictModel):
    """A point or a disc (``circle`` or ``disc``, ``radius`` [m]); cells grow by the radius."""

    shape: Literal["point", "circle", "disc"] = "point"
    radius: Length = 0.0

    @model_validator(mode="after")
    def _radius(self) -> NavigationRobot:
        if self.shape != "point" and self.radius <= 0.0:
            raise ValueError(f"robot.radius = {self.radius} must be > 0 for a {self.shape} robot")
        return self


class SensorSpec(StrictModel):
    """A range sensor: ``disc`` sees every cell within ``range``; ``rays`` only in line of sight."""

    range: Size = Field(description="[m]; cell centres within it are seen")
    model: Literal["disc", "rays"] = "disc"


class NavigationCreate(StrictModel):
    """``POST /v1/navigation``: open a session on a partly or wholly unknown grid."""

    occupancy: NavigationGrid | OccupancyGrid = Field(
        description="the map as known at the start (`?` unknown), or a ROS "
        "`nav_msgs/OccupancyGrid` (-1 unknown)"
    )
    robot: NavigationRobot = Field(default_factory=NavigationRobot)
    start: Point2
    goal: Point2
    sensor: SensorSpec
    corner_cutting: bool = Field(
        default=False, description="a diagonal step may pass a blocked side cell"
    )
    planner: Literal["dstar_lite", "mpgaa_star"] = Field(
        default="dstar_lite",
        description="the incremental planner: D* Lite (searches from the goal, keeps its "
        "values) or MPGAA* (forward A* that learns its heuristic and reuses earlier paths)",
    )


CellList = Annotated[list[Point2], Field(max_length=MAX_OBSERVED_CELLS)]


class NavigationObservations(StrictModel):
    """``POST /v1/navigation/{id}/observations``: cells seen (world cell centres [m])."""

    blocked: CellList = Field(default_factory=list)
    free: CellList = Field(default_factory=list)
    position: Point2 | None = Field(default=None, description="the robot's new position [m]")


class NavigationDiagnostics(Diagnostics):
    """How the plan was found; ``expansions`` of this plan or repair."""

    expansions: int


class NavigationResponse(ResponseModel):
    """The current path from the robot to the goal on the map known now."""

    id: str
    path: list[list[float]] = Field(description="[[x, y], ...] cell centres, robot to goal")
    length: float = Field(description="octile length [m] of the path")
    position: list[float] = Field(description="the robot's cell centre [m]")
    verification: Verification
    diagnostics: NavigationDiagnostics


class NavigationSession(ResponseModel):
    """``GET /v1/navigation/{id}``: the session, with what it knows of the map."""

    id: str
    path: list[list[float]] = Field(description="the current path (empty: none on the known map)")
    length: float | None = Field(description="octile length [m] (null: no path)")
    position: list[float] = Field(description="the robot's cell centre [m]")
    status: Literal["found", "no-path"]
    verification: Verification

    known: list[str] = Field(description="the map as known: `.` free, `@` blocked, `?` unknown")
    observations: int = Field(description="observation bodies received")
    updated_at: float = Field(description="last use [s since the epoch]; idle sessions expire")


class SimulationRequest(StrictModel):
    """``POST /v1/navigation/simulate``: the whole sense-plan-move loop on a hidden map."""

    truth: NavigationGrid | OccupancyGrid = Field(
        description="the true map, which the planner does not see (rows or a ROS OccupancyGrid)"
    )
    robot: NavigationRobot = Field(default_factory=NavigationRobot)
    start: Point2
    goal: Point2
    sensor: SensorSpec
    planner: Literal["dstar_lite", "mpgaa_star", "astar", "potential_field"] = "dstar_lite"
    compare: bool = Field(default=False, description="also report A* from scratch in the loop")
    corner_cutting: bool = False
    time_budget: float | None = Field(default=None, gt=0.0, le=600.0, description="[s]")


class PlannerRun(ResponseModel):
    """One planner over the loop; times are of its searches alone (diagnostic)."""

    planner: str
    plans: int
    expansions: int
    expansions_per_replan: float = Field(description="mean over the replans after the first plan")
    time: float = Field(description="[s] summed over its plans")


class SimulationResponse(ResponseModel):
    """The loop's outcome and its certificate."""

    status: Literal["reached", "no-path", "stuck"]
    planner: str
    travelled: list[list[float]] = Field(description="[[x, y], ...] cell centres visited")
    length: float = Field(description="octile length [m] travelled")
    optimal_length: float = Field(description="shortest length [m] on the true map")
    ratio: float = Field(description="length / optimal_length (1 when both are 0)")
    replans: int
    expansions: int
    comparison: list[PlannerRun] | None = Field(
        default=None, description="with `compare`: the planner and A* from scratch in the loop"
    )
    verification: Verification
    diagnostics: Diagnostics
