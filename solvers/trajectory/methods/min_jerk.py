"""``min_jerk``: minimum-jerk (or minimum-snap) polynomials within the limits."""

from __future__ import annotations

import numpy as np

from solvers.trajectory.min_jerk import min_jerk
from solvers.trajectory.registry import LIMIT_DRIVEN, TRAJECTORY_METHODS
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["plan_min_jerk"]


@TRAJECTORY_METHODS.register(
    "min_jerk",
    fields={"times", "durations", "velocities", "accelerations", "objective", "min_snap"},
    flags={LIMIT_DRIVEN},
    summary="minimize the integral of squared jerk (degree 5) or snap (degree 7, objective / "
    "min_snap); without times the smallest durations within the limits",
)
def plan_min_jerk(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``min_jerk`` request."""
    objective = str(spec.options.get("objective", "jerk"))
    times = None
    if spec.times is not None or spec.durations is not None:
        times = spec.absolute_times()
    limits = {d: spec.limit(d) for d in (1, 2, 3) if spec.limit(d) is not None}
    return min_jerk(
        spec.waypoints,
        times,
        spec.velocities,
        spec.accelerations,
        {d: np.asarray(v, dtype=float) for d, v in limits.items() if v is not None},
        objective,
        spec.budget,
    )
