"""Wire models of ``POST /v1/plans``: a path request plus limits, answered with a timed motion."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from schemas._base import (
    Diagnostics,
    Positive,
    ResponseModel,
    SampleRate,
    StrictModel,
    Verification,
)
from schemas.paths import PathRequest
from schemas.trajectories import TrajectoryBody

__all__ = ["PlanLimits", "PlanRequest", "PlanResponse"]

CoordinateLimits = Annotated[list[Positive], Field(min_length=2, max_length=3)]


class PlanLimits(StrictModel):
    """Per-coordinate magnitude limits: x, y [m/s, m/s^2] (and theta [rad/s, rad/s^2])."""

    velocity: CoordinateLimits
    acceleration: CoordinateLimits


class PlanRequest(PathRequest):
    """A ``/v1/paths`` request plus the limits and sampling of the timed motion."""

    limits: PlanLimits
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    smooth: bool = Field(
        default=True,
        description="smooth the searched path as a QP inside its free corridor before timing",
    )


class PlanResponse(ResponseModel):
    """The searched path, the smoothed path, the timed trajectory and one certificate."""

    method: str
    path: list[list[float]] = Field(description="the search result, start to goal")
    length: float = Field(description="planar length of `path` [m]")
    smoothed_path: list[list[float]] = Field(description="the points the trajectory passes")
    smoothed_length: float = Field(description="planar length of `smoothed_path` [m]")
    trajectory: TrajectoryBody = Field(description="coordinates x, y (and theta) over time")
    min_clearance: float = Field(
        description="proven lower bound of the clearance along the continuous motion [m]"
    )
    verification: Verification
    diagnostics: Diagnostics
    id: str | None = Field(
        default=None,
        description="set when stored (`?store=true`): the stored trajectory's id, "
        "the same as `trajectory.id`",
    )
