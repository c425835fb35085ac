"""Wire models of ``POST /v1/plans/arm``, ``POST /v1/scenes/check`` and ``GET /v1/robots``."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from schemas._base import (
    MAX_DOF,
    Coordinate,
    Positive,
    ResponseModel,
    SampleRate,
    StrictModel,
)
from schemas.robots import RobotSpec, TargetPose
from schemas.scenes import LinkDistance, PairReport, SceneSpec
from schemas.trajectories import TrajectoryBody

__all__ = [
    "ArmLimits",
    "ArmPlanRequest",
    "ArmPlanResponse",
    "CollisionModelInfo",
    "ConfigurationReport",
    "RobotInfo",
    "RobotLimits",
    "RobotsResponse",
    "SceneCheckRequest",
    "SceneCheckResponse",
    "TrajectoryClearance",
    "TrajectoryInput",
]

JointRow = Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]
PositiveVector = Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)]
Margin = Annotated[float, Field(ge=0.0, le=1.0)]
MAX_CONFIGURATIONS = 2000


class ArmLimits(StrictModel):
    """Joint speed, acceleration (and jerk) limits; omitted ones come from the robot."""

    velocity: PositiveVector | None = Field(default=None, description="[rad/s or m/s] per joint")
    acceleration: PositiveVector | None = Field(default=None, description="[rad/s^2] per joint")
    jerk: PositiveVector | None = Field(default=None, description="[rad/s^3] per joint")


class ArmPlanRequest(StrictModel):
    """Plan a collision-free, time-optimal joint motion from ``start`` to ``goal``."""

    robot: RobotSpec
    scene: SceneSpec | None = None
    start: JointRow = Field(description="joint configuration at t = 0 [rad or m]")
    goal: JointRow | TargetPose = Field(
        description="joint configuration, or the tip's pose (solved by IK, collision-free)"
    )
    limits: ArmLimits | None = None
    margin: Margin = Field(default=0.0, description="clearance to keep [m]")
    time_budget: Annotated[float, Field(gt=0.0, le=60.0)] = Field(
        default=2.0, description="planning time budget [s]"
    )
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class ArmPlanResponse(TrajectoryBody):
    """The certified joint trajectory, its waypoints and its proven clearance."""

    path: list[list[float]] = Field(description="joint waypoints the motion passes [rad or m]")
    goal_joints: list[float] = Field(description="the goal configuration (IK's, for a pose)")
    min_clearance: float | None = Field(
        description="proven lower bound of the clearance to obstacles [m]; null: no obstacle"
    )
    seed: str = Field(description="the seed whose optimized path was certified")


class TrajectoryInput(StrictModel):
    """A trajectory body's polynomial: breakpoints and coefficients (M x dof x (degree+1))."""

    breakpoints: Annotated[list[Coordinate], Field(min_length=2, max_length=20_001)]
    coefficients: Annotated[
        list[
            Annotated[
                list[Annotated[list[Coordinate], Field(min_length=1, max_length=12)]],
                Field(min_length=1, max_length=MAX_DOF),
            ]
        ],
        Field(min_length=1, max_length=20_000),
    ]


class SceneCheckRequest(StrictModel):
    """Configurations, or a trajectory, against a scene."""

    robot: RobotSpec
    scene: SceneSpec | None = None
    configurations: (
        Annotated[list[JointRow], Field(min_length=1, max_length=MAX_CONFIGURATIONS)] | None
    ) = None
    trajectory: TrajectoryInput | None = None
    margin: Margin = Field(default=0.0, description="clearance the trajectory check proves [m]")


class ConfigurationReport(ResponseModel):
    """One configuration: colliding pairs, the smallest distance per link and overall."""

    index: int
    colliding: list[PairReport]
    links: list[LinkDistance]
    min_distance: float | None = Field(description="smallest signed distance [m]; null: no pair")


class TrajectoryClearance(ResponseModel):
    """The proven lower bound of the clearance along a trajectory."""

    lower_bound: float | None = Field(description="robot to obstacles [m]; null: no obstacle")
    self_lower_bound: float | None = Field(
        description="between links [m]; null: no self pair to check"
    )
    t: float
    samples: int
    margin: float
    ok: bool
    nearest: PairReport | None = None


class SceneCheckResponse(ResponseModel):
    """Per configuration (if given) and for the trajectory (if given)."""

    configurations: list[ConfigurationReport] | None = None
    trajectory: TrajectoryClearance | None = None


class RobotLimits(ResponseModel):
    """Per-joint limits of a preset."""

    position: list[list[float]]
    velocity: list[float]
    acceleration: list[float]


class CollisionModelInfo(ResponseModel):
    """How a preset's collision model is made."""

    shapes: int
    kinds: dict[str, int]
    links: list[str]
    self_pairs: int


class RobotInfo(ResponseModel):
    """One preset robot."""

    name: str
    dof: int
    joint_names: list[str]
    limits: RobotLimits
    collision_model: CollisionModelInfo | None = None


class RobotsResponse(ResponseModel):
    """Every preset."""

    robots: list[RobotInfo]
