"""``ptp``: time-optimal trapezoids from the limits, stopping at every waypoint."""

from __future__ import annotations

from solvers.trajectory._request_checks import require_limits
from solvers.trajectory.ptp import ptp, refuse_unsupported
from solvers.trajectory.registry import LIMIT_DRIVEN, TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_ptp"]


#: What a ptp request with times does instead.
_TIMED = (
    "method 'ptp' sets its own times from the limits; drop it, or use method 'lspb' with a "
    "blend_acceleration for a given time"
)


@TRAJECTORY_METHODS.register(
    "ptp",
    fields={"velocities", "accelerations", "sync"},
    flags={LIMIT_DRIVEN},
    hints={"times": _TIMED, "durations": _TIMED},
    summary="time-optimal trapezoid per joint from limits.velocity and limits.acceleration, "
    "rest at every waypoint (velocities/accelerations may only say 0)",
)
def plan_ptp(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``ptp`` request."""
    refuse_unsupported(spec)
    velocity, acceleration = require_limits(spec.method, spec.max_velocity, spec.max_acceleration)
    return ptp(spec.waypoints, velocity, acceleration, spec.sync)
