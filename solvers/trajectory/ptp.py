"""Point-to-point motion from the limits (PTP): a trapezoidal profile per joint.

Each joint moves from rest to rest with the time-optimal trapezoid of its
``max_velocity`` and ``max_acceleration`` (a triangle when the limit speed is
not reached): ``T_j = |dq_j| / v_j + v_j / a_j`` or ``T_j = 2 sqrt(|dq_j| / a_j)``.

* ``sync = "time"``: the slowest joint sets ``T = max_j T_j``; every other joint
  is re-solved for ``T`` with its own acceleration limit (its blend is shorter
  and its cruise slower, so both limits still hold).
* ``sync = "none"``: each joint uses its own ``T_j`` and then stands still.

More than two waypoints are consecutive moves that stop at each waypoint; a
move starts when every joint has arrived at the previous waypoint.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import Promises
from solvers.errors import InvalidInput
from solvers.trajectory._blends import (
    JointPieces,
    assemble,
    hold,
    join,
    rest_to_rest,
    stop_promises,
    time_optimal,
)
from solvers.trajectory._request_checks import (
    refuse_motion_at_waypoints,
    refuse_unbounded_limit,
    require_limits,
)
from solvers.trajectory._result import MotionResult
from solvers.trajectory.planner import TrajectorySpec, register_method

__all__ = ["ptp", "refuse_unsupported"]

FloatArray = NDArray[np.float64]

#: A joint whose own time is this close to the segment's time uses the segment's time.
_SAME_TIME = 1e-12


def ptp(
    waypoints: FloatArray,
    max_velocity: FloatArray,
    max_acceleration: FloatArray,
    sync: str = "time",
    start_time: float = 0.0,
    method_name: str = "ptp",
) -> MotionResult:
    """Time-optimal trapezoids through ``waypoints`` (N x dof), stopping at each.

    ``max_velocity`` [unit/s] and ``max_acceleration`` [unit/s^2] per joint.
    """
    started = time.perf_counter()
    n, dof = waypoints.shape
    per_joint: list[list[JointPieces]] = [[] for _ in range(dof)]
    times = [start_time]
    notes: list[str] = []
    for k in range(n - 1):
        q0, q1 = waypoints[k], waypoints[k + 1]
        own = [
            time_optimal(float(q1[j] - q0[j]), float(max_velocity[j]), float(max_acceleration[j]))
            for j in range(dof)
        ]
        duration = max(own)
        t0 = times[-1]
        t1 = t0 + duration
        times.append(t1)
        if t1 == t0:  # no move, or one too small to take a representable time
            notes.append(f"waypoints[{k + 1}] equals waypoints[{k}]: that move takes no time")
            continue
        for j in range(dof):
            same = sync == "time" or duration - own[j] <= _SAME_TIME * duration
            arrive = t1 if same else t0 + own[j]  # == t0: a move below the time resolution
            pieces = []
            if arrive > t0:
                pieces.append(
                    rest_to_rest(float(q0[j]), float(q1[j]), t0, arrive, float(max_acceleration[j]))
                )
            if arrive < t1:
                pieces.append(hold(float(q1[j]), arrive, t1))
            per_joint[j].append(join(pieces))
    if times[-1] == start_time:
        raise InvalidInput(
            "every waypoint equals waypoints[0]: there is no motion to time", loc=("waypoints",)
        )
    trajectory = assemble([join(p) for p in per_joint])
    boundary, vias = stop_promises(waypoints, np.asarray(times))
    promises = Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=1,
        limits={1: np.asarray(max_velocity, float), 2: np.asarray(max_acceleration, float)},
    )
    profile = "all joints end together" if sync == "time" else "each joint at its own time"
    return MotionResult(
        trajectory=trajectory,
        promises=promises,
        formulation=(
            f"{method_name}: time-optimal trapezoid per joint from the limits, sync = {sync} "
            f"({profile}), stopping at each of {n} waypoints (closed form)"
        ),
        solver="closed form",
        timings={"solve": time.perf_counter() - started},
        notes=notes,
    )


def _no_times(spec: TrajectorySpec) -> None:
    given = (
        "times" if spec.times is not None else "durations" if spec.durations is not None else None
    )
    if given is not None:
        raise InvalidInput(
            f"method 'ptp' sets its own times from the limits; drop {given}, or use "
            "method 'lspb' with a blend_acceleration for a given time",
            loc=(given,),
        )


def refuse_unsupported(spec: TrajectorySpec) -> None:
    """Refuse what a stop-at-rest blend method cannot honour: motion at waypoints, jerk limits."""
    refuse_motion_at_waypoints(
        spec.method, spec.velocities, spec.accelerations, "starts and ends at rest"
    )
    refuse_unbounded_limit(spec.method, "jerk", spec.max_jerk, "acceleration")


@register_method("ptp")
def _ptp(spec: TrajectorySpec) -> MotionResult:
    _no_times(spec)
    refuse_unsupported(spec)
    velocity, acceleration = require_limits(spec.method, spec.max_velocity, spec.max_acceleration)
    return ptp(spec.waypoints, velocity, acceleration, spec.sync)
