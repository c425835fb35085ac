"""``quintic``: quintic polynomials with position, velocity and acceleration conditions."""

from __future__ import annotations

from solvers.trajectory import polynomial
from solvers.trajectory.methods.cubic import via_mode
from solvers.trajectory.registry import TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_quintic"]


@TRAJECTORY_METHODS.register(
    "quintic",
    fields={"times", "durations", "velocities", "accelerations", "via_velocities"},
    summary="quintic per segment at the given times; velocities and accelerations at the "
    "waypoints (ends default to rest), via velocities heuristic, continuous_acceleration or given",
)
def plan_quintic(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``quintic`` request."""
    return polynomial.quintic(
        spec.waypoints, spec.absolute_times(), spec.velocities, spec.accelerations, via_mode(spec)
    )
