"""``linear``: straight joint-space segments (the course's linear interpolation)."""

from __future__ import annotations

from solvers.errors import InvalidInput
from solvers.trajectory._request_checks import refuse_motion_at_waypoints, refuse_unbounded_limit
from solvers.trajectory.linear import linear, linear_at_times
from solvers.trajectory.registry import TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_linear"]


@TRAJECTORY_METHODS.register(
    "linear",
    fields={"times", "durations", "velocities", "accelerations"},
    summary="straight segments at the given times, or timed by limits.velocity and "
    "sample_rate (velocities/accelerations may only say 0)",
)
def plan_linear(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``linear`` request."""
    refuse_motion_at_waypoints(
        spec.method, spec.velocities, spec.accelerations, "sets its own constant segment speeds"
    )
    refuse_unbounded_limit(spec.method, "acceleration", spec.max_acceleration, "velocity")
    refuse_unbounded_limit(spec.method, "jerk", spec.max_jerk, "velocity")
    if spec.times is not None or spec.durations is not None:
        return linear_at_times(spec.waypoints, spec.absolute_times())
    if spec.max_velocity is None:
        raise InvalidInput(
            "method 'linear' without times needs limits.velocity (w_max, one positive value per "
            "joint) to set the segment times",
            loc=("limits", "velocity"),
        )
    return linear(spec.waypoints, spec.max_velocity, spec.sample_rate)
