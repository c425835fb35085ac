"""Wire models of ``POST /v1/trajectories`` and the shared trajectory body."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from schemas._base import (
    MAX_DOF,
    MAX_WAYPOINTS,
    Coordinate,
    Diagnostics,
    Duration,
    Positive,
    ResponseModel,
    SampleRate,
    StrictModel,
    Time,
    Verification,
)
from schemas.robots import RobotSpec

__all__ = [
    "JointLimits",
    "Samples",
    "TrajectoryBody",
    "TrajectoryMethod",
    "TrajectoryRequest",
    "TrajectoryResponse",
]

TrajectoryMethod = Literal[
    "ptp", "linear", "cubic", "quintic", "lspb", "multi_lspb", "time_optimal", "min_jerk"
]

JointVector = Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]
OptionalJointVector = Annotated[list[Coordinate | None], Field(min_length=1, max_length=MAX_DOF)]
PositiveVector = Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)]
ToolVelocity = Annotated[list[Coordinate], Field(min_length=2, max_length=6)]


class JointLimits(StrictModel):
    """Per-joint magnitude limits [rad/s, rad/s^2, rad/s^3 or m/s, ...]."""

    velocity: PositiveVector | None = None
    acceleration: PositiveVector | None = None
    jerk: PositiveVector | None = None


class TrajectoryRequest(StrictModel):
    """A joint-space trajectory request; which fields apply depends on ``method``.

    Each method reads ``method``, ``waypoints``, ``limits``, ``sample_rate``,
    ``strict`` and its own fields (the table of the request body, generated
    from the method registry); any other field set to a value other than null
    is refused with a 422 naming the field and the method.
    """

    method: TrajectoryMethod
    waypoints: Annotated[list[JointVector], Field(min_length=2, max_length=MAX_WAYPOINTS)] = Field(
        description="N x dof joint positions [rad or m], one row per waypoint"
    )
    times: Annotated[list[Time], Field(min_length=2, max_length=MAX_WAYPOINTS)] | None = Field(
        default=None, description="N absolute times [s], strictly increasing"
    )
    durations: Annotated[list[Duration], Field(min_length=1, max_length=MAX_WAYPOINTS)] | None = (
        Field(default=None, description="N-1 segment durations [s]")
    )
    velocities: (
        Annotated[list[OptionalJointVector | None], Field(min_length=2, max_length=MAX_WAYPOINTS)]
        | None
    ) = Field(default=None, description="N x dof velocities, null = free; ends default to rest")
    accelerations: (
        Annotated[list[OptionalJointVector | None], Field(min_length=2, max_length=MAX_WAYPOINTS)]
        | None
    ) = Field(default=None, description="N x dof accelerations, null = free; ends default to rest")
    via_velocities: Literal["heuristic", "continuous_acceleration", "given", "cartesian"] = Field(
        default="heuristic",
        description="cubic, quintic. heuristic: 0 where the slope changes sign, else the mean "
        "slope; continuous_acceleration: C2 spline; given: from `velocities`; cartesian (cubic): "
        "from `tool_velocities` through the Jacobian of `robot`",
    )
    robot: RobotSpec | None = Field(
        default=None, description="with via_velocities = 'cartesian': the arm the joints belong to"
    )
    tool_velocities: (
        Annotated[list[ToolVelocity | None], Field(min_length=2, max_length=MAX_WAYPOINTS)] | None
    ) = Field(
        default=None,
        description="with via_velocities = 'cartesian': the tool's velocity at every waypoint, "
        "[vx, vy(, wz)] planar or [vx, vy, vz(, wx, wy, wz)] [m/s, rad/s]; null ends = rest",
    )
    blend_acceleration: (
        PositiveVector
        | Annotated[list[PositiveVector], Field(min_length=2, max_length=MAX_WAYPOINTS)]
        | None
    ) = Field(
        default=None,
        description="lspb, multi_lspb: blend acceleration magnitudes per joint, or N x dof "
        "(multi_lspb)",
    )
    limits: JointLimits | None = None
    sync: Literal["time", "phase", "none"] = Field(
        default="time",
        description="ptp, lspb (without times), time_optimal: time = every joint arrives "
        "together; phase (time_optimal) = together and on one straight line in joint space "
        "(when the boundary states are parallel to the displacement, else time, said in "
        "diagnostics); none = each at its own minimum time, then continues at its goal "
        "velocity and acceleration",
    )
    objective: Literal["jerk", "snap", "min_jerk", "min_snap"] = Field(
        default="jerk",
        description="min_jerk: minimize the integral of squared jerk (degree 5, C2 at via points) "
        "or of squared snap (degree 7, C3); 'min_jerk' / 'min_snap' are the same two",
    )
    min_snap: bool | None = Field(
        default=None,
        description="min_jerk: true = objective 'snap', false = 'jerk' (the same switch by "
        "another name; it must agree with `objective` when both are given)",
    )
    pass_through: bool = Field(default=False, description="multi_lspb: reach every via point")
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class Samples(ResponseModel):
    """Trajectory samples at ``t_0 + k / sample_rate`` and at ``t_M``."""

    t: list[float]
    position: list[list[float]]
    velocity: list[list[float]]
    acceleration: list[list[float]]


class TrajectoryBody(ResponseModel):
    """The one output shape of motion: a piecewise polynomial per coordinate."""

    method: str
    dof: int
    duration: float = Field(description="t_M - t_0 [s]")
    breakpoints: list[float] = Field(description="[t_0, ..., t_M], absolute seconds")
    coefficients: list[list[list[float]]] = Field(
        description="M x dof x (degree+1), local time, ascending powers"
    )
    samples: Samples | None = None
    verification: Verification
    diagnostics: Diagnostics
    id: str | None = Field(default=None, description="set when stored (`?store=true`)")


class TrajectoryResponse(TrajectoryBody):
    """Answer of ``POST /v1/trajectories``."""
