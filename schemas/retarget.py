"""Wire models of ``POST /v1/trajectories/{id}/retarget``: a new target mid-motion."""

from __future__ import annotations

from pydantic import Field

from schemas._base import ResponseModel, SampleRate, StrictModel, Time
from schemas.trajectories import JointLimits, JointVector, TrajectoryBody

__all__ = ["RetargetLink", "RetargetRequest", "RetargetResponse", "TargetState"]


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
