"""Wire models of ``/v1/programs``: teach points, then replay them as a trajectory."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from schemas._base import (
    MAX_DOF,
    Coordinate,
    Duration,
    Positive,
    ResponseModel,
    SampleRate,
    StrictModel,
    Time,
)
from schemas.trajectories import JointLimits, TrajectoryBody, TrajectoryMethod

__all__ = [
    "MAX_PROGRAM_PAGE",
    "PointCreate",
    "Program",
    "ProgramCreate",
    "ProgramList",
    "ProgramPoint",
    "ProgramSummary",
    "RecordingRequest",
    "RecordingResponse",
    "ReplayRequest",
]

#: Most readings in one recording.
MAX_READINGS = 200_000

#: Most programs in one page of ``GET /v1/programs``.
MAX_PROGRAM_PAGE = 500

Speed = Annotated[
    Positive,
    Field(
        description="joint speed [rad/s or m/s]: a move takes max_j |dq_j| / speed, "
        "the average speed of the joint that moves furthest"
    ),
]


class ProgramCreate(StrictModel):
    """A new, empty program."""

    name: Annotated[str, Field(min_length=1, max_length=200)]
    dof: Annotated[int, Field(ge=1, le=MAX_DOF)] = Field(description="joints of every point")
    speed: Speed | None = Field(default=None, description="default speed of a move")
    limits: JointLimits | None = Field(
        default=None, description="joint limits every replay must respect"
    )


class PointCreate(StrictModel):
    """A taught point: where the joints are, and how fast to move there."""

    positions: Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)] = Field(
        description="joint positions [rad or m], one per joint"
    )
    speed: Speed | None = Field(
        default=None, description="speed of the move to this point (else the program's)"
    )
    dwell: Duration | None = Field(
        default=None,
        description="when this point repeats the one before it: how long the robot waits "
        "there [s] (else the replay's dwell)",
    )


class ProgramPoint(ResponseModel):
    """A stored point of a program."""

    index: int = Field(description="0-based position in the program")
    positions: list[float]
    speed: float | None
    dwell: float | None = Field(
        default=None, description="its own dwell [s] where it repeats the point before it"
    )


class ProgramSummary(ResponseModel):
    """A program in a list."""

    id: str
    name: str
    dof: int
    speed: float | None
    created_at: float = Field(description="Unix time [s]")


class Program(ProgramSummary):
    """A program with its limits and its points in teaching order."""

    limits: JointLimits | None
    points: list[ProgramPoint]


class ProgramList(ResponseModel):
    """One page of programs, oldest first."""

    total: int
    programs: list[ProgramSummary]


class ReplayRequest(StrictModel):
    """How to turn the taught points into a trajectory."""

    method: TrajectoryMethod = Field(
        default="cubic",
        description="any method of POST /v1/trajectories; time-based methods get their "
        "durations from the taught speeds, limit-driven ones (ptp) from the program's limits",
    )
    speed: Speed | None = Field(
        default=None, description="one speed for every move, overriding the taught ones"
    )
    start_time: Time = Field(default=0.0, description="time of the first point [s]")
    dwell: Duration = Field(
        default=1.0,
        description="how long the robot waits [s] where a point was taught twice in a row "
        "(each repetition is one dwell), unless the repeated point carries its own dwell",
    )
    via_velocities: Literal["heuristic", "continuous_acceleration"] = "heuristic"
    blend_acceleration: (
        Annotated[list[Positive], Field(min_length=1, max_length=MAX_DOF)] | None
    ) = Field(default=None, description="lspb / multi_lspb: blend acceleration per joint")
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class RecordingRequest(StrictModel):
    """``POST /v1/programs/{id}/recording``: joint readings taught by demonstration."""

    times: list[Time] = Field(
        min_length=4, max_length=MAX_READINGS, description="reading times [s], increasing"
    )
    positions: list[Annotated[list[Coordinate], Field(min_length=1, max_length=MAX_DOF)]] = Field(
        min_length=4, max_length=MAX_READINGS, description="one row of joint positions a reading"
    )
    tolerance: Positive = Field(
        description="largest deviation [rad or m] of the stored motion from any reading"
    )
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")


class RecordingResponse(TrajectoryBody):
    """The stored smooth motion (its ``id`` replays, tables and streams it)."""

    readings: int
    max_deviation: list[float] = Field(
        description="per joint, the largest |q(t_i) - reading_i| [rad or m] over the readings"
    )
