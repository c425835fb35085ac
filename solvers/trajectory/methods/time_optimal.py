"""``time_optimal``: minimum-time profiles within velocity, acceleration (and jerk) limits."""

from __future__ import annotations

from solvers.errors import InvalidInput
from solvers.trajectory.registry import LIMIT_DRIVEN, TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec
from solvers.trajectory.time_optimal import time_optimal_from_spec

__all__ = ["plan_time_optimal"]


@TRAJECTORY_METHODS.register(
    "time_optimal",
    fields={"times", "durations", "velocities", "accelerations", "sync"},
    flags={LIMIT_DRIVEN},
    summary="two states: per-joint time-optimal profiles (jerk-limited with limits.jerk), "
    "synchronized by sync; more waypoints: time-optimal path timing; times/durations "
    "fix the total duration",
)
def plan_time_optimal(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``time_optimal`` request (the spec handling lives beside the math)."""
    if "sync" in spec.given and spec.waypoints.shape[0] > 2:
        raise InvalidInput(
            "sync is not used by method 'time_optimal' through more than two waypoints (one "
            "path timing moves every joint together); leave it out",
            loc=("sync",),
        )
    return time_optimal_from_spec(spec)
