"""Wire models of ``POST /v1/trajectories/cartesian`` and ``POST /v1/trajectories/track``."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from schemas._base import (
    MAX_DOF,
    Coordinate,
    Positive,
    ResponseModel,
    SampleRate,
    StrictModel,
)
from schemas.robots import Angle, Quaternion, RobotSpec, TargetPose
from schemas.scenes import SceneSpec
from schemas.trajectories import TrajectoryBody

__all__ = [
    "CartesianDeviation",
    "CartesianLimits",
    "CartesianRequest",
    "CartesianResponse",
    "MeetingState",
    "Target",
    "TrackRequest",
    "TrackResponse",
    "TrackingSummary",
    "ViaPoints",
]

JointVector = Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]
PositiveVector = Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)]
Threshold = Annotated[float, Field(ge=0.0, le=1.0e6)]


class CartesianLimits(StrictModel):
    """Joint speed and acceleration limits; they override the robot's own."""

    velocity: PositiveVector | None = Field(default=None, description="[rad/s or m/s] per joint")
    acceleration: PositiveVector | None = Field(
        default=None, description="[rad/s^2 or m/s^2] per joint"
    )


class CartesianRequest(StrictModel):
    """Move the hand on a straight line from where ``start`` puts it to ``goal``."""

    robot: RobotSpec
    start: JointVector = Field(description="joint configuration at t = 0 [rad or m]")
    goal: TargetPose
    segments: Annotated[int, Field(ge=1, le=1000)] | None = Field(
        default=None, description="K segments (K - 1 via points); default 10 unless tolerance"
    )
    tolerance: Annotated[float, Field(ge=1e-7, le=10.0)] | None = Field(
        default=None,
        description="largest distance [m] of the hand from the line; via points are added until "
        "the motion between them stays within it",
    )
    timing: Literal["linear", "cubic", "quintic"] = Field(
        default="linear",
        description="linear: joint-linear segments at the joints' top speed (the course's "
        "algorithm); cubic / quintic: C2 cubic or C4 quintic spline through the via points",
    )
    limits: CartesianLimits | None = None
    scene: SceneSpec | None = Field(
        default=None,
        description="obstacles (waypath or MoveIt shape); the robot needs a collision model "
        "(urdf, or the panda / ur5e preset)",
    )
    margin: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        default=0.0, description="clearance to keep from the scene's obstacles [m]"
    )
    min_manipulability: Threshold | None = Field(
        default=None,
        description="singularity margin: the line is refused where sqrt(det(J J^T)) is below it "
        "(default 1e-2 R^2 planar, 1e-3 R^3 spatial, R = the arm's reach)",
    )
    max_points: Annotated[int, Field(ge=2, le=4000)] = Field(
        default=512, description="most via points the tolerance mode may use"
    )
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class CartesianDeviation(ResponseModel):
    """Largest distance of the hand from the line over the returned motion."""

    max: float = Field(description="largest distance found by FK of dense samples [m]")
    t: float = Field(description="time of that sample [s]")
    s: float = Field(description="line parameter of its nearest line point (0 start, 1 goal)")
    bound: float = Field(description="proven upper bound over the whole motion [m]")
    evaluations: int = Field(description="forward-kinematics evaluations used")
    max_orientation: float | None = Field(
        default=None,
        description="largest angle [rad] between the hand's orientation and the line's at the "
        "nearest line point, measured at 50 times per segment (sampled, not a bound)",
    )


class ViaPoints(ResponseModel):
    """The line points the motion passes exactly (start and goal included)."""

    count: int
    s: list[float]
    t: list[float]
    position: list[list[float]] = Field(description="hand positions on the line [m]")
    joints: list[list[float]]


class CartesianResponse(TrajectoryBody):
    """Joint-space trajectory of a straight-line hand motion."""

    cartesian_deviation: CartesianDeviation
    via_points: ViaPoints
    min_manipulability: float = Field(description="the singularity margin used")
    smallest_manipulability: float = Field(description="smallest along the line (IK scan)")


class Target(StrictModel):
    """A part on a conveyor: its pose at t = 0 and its constant velocity."""

    position: Annotated[list[Coordinate], Field(min_length=2, max_length=3)] = Field(
        description="position at t = 0 [m]"
    )
    velocity: Annotated[
        list[Annotated[float, Field(ge=-100.0, le=100.0)]], Field(min_length=2, max_length=3)
    ] = Field(description="constant velocity [m/s]")
    orientation: Angle | Quaternion | None = Field(
        default=None, description="the part's orientation (constant); omitted: the start's"
    )


class TrackRequest(StrictModel):
    """Meet a moving part as early as the limits allow, then follow it."""

    robot: RobotSpec
    start: JointVector = Field(description="joint configuration at t = 0, at rest [rad or m]")
    target: Target
    tracking_time: Annotated[float, Field(gt=0.0, le=600.0)] = Field(
        description="how long to follow the part after meeting it [s]"
    )
    limits: CartesianLimits | None = None
    scene: SceneSpec | None = Field(
        default=None,
        description="obstacles (waypath or MoveIt shape); the robot needs a collision model "
        "(urdf, or the panda / ur5e preset)",
    )
    margin: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        default=0.0, description="clearance to keep from the scene's obstacles [m]"
    )
    min_manipulability: Threshold | None = None
    max_meeting_time: Annotated[float, Field(gt=0.0, le=600.0)] = Field(
        default=30.0, description="latest meeting time searched [s]"
    )
    knot_interval: Annotated[float, Field(ge=1e-3, le=10.0)] = Field(
        default=0.05, description="time between IK knots while tracking [s]"
    )
    tracking_tolerance: Annotated[float, Field(ge=1e-9, le=1.0)] = Field(
        default=1e-4, description="largest hand-to-part distance while tracking [m]"
    )
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class MeetingState(ResponseModel):
    """Hand and part at the meeting time."""

    position: list[float]
    velocity: list[float]
    joints: list[float]
    joint_velocity: list[float]


class TrackingSummary(ResponseModel):
    """How closely the hand follows the part after meeting it."""

    max_distance: float = Field(description="largest hand-to-part distance, dense FK [m]")
    bound: float = Field(description="proven upper bound over the tracking phase [m]")
    t: float = Field(description="time of the largest distance [s]")
    knots: int = Field(description="IK knots of the tracking phase")


class TrackResponse(TrajectoryBody):
    """Approach (quintic) and tracking (cubic Hermite through IK knots) in joint space."""

    meeting_time: float = Field(description="when the hand meets the part [s]")
    meeting: MeetingState
    tracking: TrackingSummary
