"""``lspb``: linear segments with parabolic blends, rest at every waypoint."""

from __future__ import annotations

from solvers.errors import InvalidInput
from solvers.trajectory._blends import designed_acceleration_limit
from solvers.trajectory._request_checks import require_limits
from solvers.trajectory.lspb import blend_acceleration_of, lspb
from solvers.trajectory.ptp import ptp, refuse_unsupported
from solvers.trajectory.registry import TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_lspb"]


@TRAJECTORY_METHODS.register(
    "lspb",
    fields={"times", "durations", "blend_acceleration", "velocities", "accelerations", "sync"},
    summary="line + parabolic blends per segment with blend_acceleration (else "
    "limits.acceleration) at the given times; without times the ptp trapezoids (sync applies)",
)
def plan_lspb(spec: TrajectorySpec) -> MotionResult:
    """Plan an ``lspb`` request."""
    refuse_unsupported(spec)
    if spec.times is None and spec.durations is None:
        velocity, acceleration = require_limits(
            spec.method, spec.max_velocity, spec.max_acceleration
        )
        return ptp(spec.waypoints, velocity, acceleration, spec.sync, method_name="lspb")
    if "sync" in spec.given:
        raise InvalidInput(
            "sync is not used by method 'lspb' with times or durations (every segment takes its "
            "given time); leave it out",
            loc=("sync",),
        )
    acceleration = blend_acceleration_of(spec)
    if acceleration.ndim != 1:
        raise InvalidInput(
            "method 'lspb' takes one blend_acceleration per joint; per-waypoint blend "
            "accelerations (N x dof) are for method 'multi_lspb'",
            loc=("blend_acceleration",),
        )
    result = lspb(
        spec.waypoints,
        spec.absolute_times(),
        acceleration,
        spec.max_velocity,
        spec.max_acceleration,
    )
    return designed_acceleration_limit(result, spec.max_acceleration)
