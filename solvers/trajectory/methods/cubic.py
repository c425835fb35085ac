"""``cubic``: cubic polynomials through every waypoint at the given times."""

from __future__ import annotations

from solvers.errors import InvalidInput
from solvers.trajectory import polynomial
from solvers.trajectory.registry import TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_cubic", "via_mode"]


def via_mode(spec: TrajectorySpec) -> polynomial.ViaMode:
    """``spec.via_velocities`` as the polynomial methods take it (``cartesian`` resolved)."""
    mode = spec.via_velocities
    if mode not in ("heuristic", "continuous_acceleration", "given"):
        raise InvalidInput(
            f"via_velocities = {mode!r} is not supported by method {spec.method!r}",
            loc=("via_velocities",),
        )
    return mode  # type: ignore[return-value]


@TRAJECTORY_METHODS.register(
    "cubic",
    fields={"times", "durations", "velocities", "via_velocities", "robot", "tool_velocities"},
    hints={"accelerations": "a cubic cannot also meet accelerations; use method = 'quintic'"},
    summary="cubic per segment at the given times; via velocities heuristic, C2 "
    "(continuous_acceleration), given, or cartesian (tool twists through the Jacobian)",
)
def plan_cubic(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``cubic`` request."""
    return polynomial.cubic(spec.waypoints, spec.absolute_times(), spec.velocities, via_mode(spec))
