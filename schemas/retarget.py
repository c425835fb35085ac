"""Wire models of ``POST /v1/trajectories/{id}/retarget``: a new target mid-motion."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from schemas._base import Coordinate, ResponseModel, SampleRate, StrictModel, Time
from schemas.cartesian import TrackRequest, TrackResponse
from schemas.robots import Angle, Quaternion
from schemas.trajectories import JointLimits, JointVector, TrajectoryBody

__all__ = [
    "RetargetLink",
    "RetargetRequest",
    "RetargetResponse",
    "TargetState",
    "TrackObservation",
    "TrackRetargetResponse",
]


class TargetState(StrictModel):
    """The new goal state per joint; velocity and acceleration default to rest."""

    position: JointVector = Field(description="goal joint positions [rad or m]")
    velocity: JointVector | None = Field(default=None, description="goal velocities, default 0")
    acceleration: JointVector | None = Field(
        default=None, description="goal accelerations (needs limits.jerk), default 0"
    )


class RetargetRequest(StrictModel):
    """Keep the stored motion up to ``at``, then move time-optimally to ``target``."""

    at: Time = Field(
        description="the time [s] (absolute, on the stored trajectory's clock) from which the "
        "motion changes; t_0 <= at <= t_M"
    )
    target: TargetState
    limits: JointLimits | None = Field(
        default=None,
        description="velocity and acceleration (and jerk) limits of the new motion; default: the "
        "limits stored with the trajectory (a retargeted answer stores them), else required",
    )
    sample_rate: SampleRate = Field(default=0.0, description="samples per second [Hz], 0 = none")
    strict: bool = Field(
        default=True, description="false: return an answer even if its certificate fails"
    )


class RetargetLink(ResponseModel):
    """Where a retargeted trajectory came from."""

    id: str = Field(description="the trajectory it was retargeted from")
    at: float = Field(description="the time [s] from which it differs from that one")


class RetargetResponse(TrajectoryBody):
    """Answer of the retarget: a new stored trajectory (its own ``id``)."""

    retargeted_from: RetargetLink
    limits: JointLimits = Field(description="the limits of the new motion (stored with it)")


class TrackObservation(StrictModel):
    """The part seen again: its measured position and velocity at time ``t``."""

    t: Time = Field(
        description="when the part was measured [s], on the stored answer's clock; the motion "
        "changes from then on"
    )
    position: Annotated[list[Coordinate], Field(min_length=2, max_length=3)] = Field(
        description="the part's position at t [m]"
    )
    velocity: Annotated[
        list[Annotated[float, Field(ge=-100.0, le=100.0)]], Field(min_length=2, max_length=3)
    ] = Field(description="the part's velocity from t on [m/s]")
    orientation: Angle | Quaternion | None = Field(
        default=None, description="the part's orientation; omitted: the hand's at t"
    )
    track: TrackRequest = Field(
        description="the request the stored answer answered (a stored answer does not keep its "
        "request): its robot, limits and tracking options are used again; its start and "
        "target are superseded by the stored motion and this observation"
    )


class TrackRetargetResponse(TrackResponse):
    """The retargeted track: a new stored answer (its own ``id``)."""

    retargeted_from: RetargetLink
