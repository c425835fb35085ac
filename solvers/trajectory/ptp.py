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

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import Promises
from solvers.errors import InvalidInput, TooLarge
from solvers.trajectory import _profile_kernel as kernel
from solvers.trajectory._blends import MAX_PIECES, stop_promises
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._request_checks import (
    refuse_motion_at_waypoints,
    refuse_unbounded_limit,
)
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["ptp", "refuse_unsupported"]

FloatArray = NDArray[np.float64]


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
    Each move is one call of the compiled two-state kernel
    (:mod:`solvers.trajectory._profile_kernel`, without a jerk limit): the
    same trapezoids as ``time_optimal`` between two rest states.
    """
    started = time.perf_counter()
    n, dof = waypoints.shape
    points = np.ascontiguousarray(waypoints, dtype=float)
    v = np.ascontiguousarray(max_velocity, dtype=float)
    a = np.ascontiguousarray(max_acceleration, dtype=float)
    rest, no_jerk = np.zeros(dof), np.full(dof, math.inf)
    moves: list[PiecewisePolynomial] = []
    times = [start_time]
    notes: list[str] = []
    segments = 0
    for k in range(n - 1):
        q0, q1, t0 = points[k], points[k + 1], times[-1]
        _, _, own, breaks, coefficients = kernel.plan_two_state(
            q0, q1, rest, rest, v, a, no_jerk, kernel.NONE, 0.0, t0
        )
        duration = float(own.max())
        times.append(t0 + duration)
        if times[-1] == t0:  # no move, or one too small to take a representable time
            notes.append(f"waypoints[{k + 1}] equals waypoints[{k}]: that move takes no time")
            continue
        if sync == "time":  # every joint re-solved to arrive with the slowest
            _, _, _, breaks, coefficients = kernel.plan_two_state(
                q0, q1, rest, rest, v, a, no_jerk, kernel.GIVEN, duration, t0
            )
        segments += breaks.size - 1
        if segments * dof > MAX_PIECES:
            raise TooLarge(
                f"the answer would have over {segments} segments (every joint's blend knots "
                f"merged) x {dof} joints = {segments * dof} polynomials; the cap is "
                f"{MAX_PIECES}: send fewer waypoints or joints per request",
                loc=("waypoints",),
                extras={"limit": MAX_PIECES, "polynomials": segments * dof},
            )
        moves.append(PiecewisePolynomial(breaks, coefficients))
    if not moves:
        raise InvalidInput(
            "every waypoint equals waypoints[0]: there is no motion to time", loc=("waypoints",)
        )
    trajectory = PiecewisePolynomial.concatenate(moves)
    boundary, vias = stop_promises(waypoints, np.asarray(times))
    promises = Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=1,
        limits={1: v, 2: a},
    )
    profile = "all joints end together" if sync == "time" else "each joint at its own time"
    return MotionResult(
        trajectory=trajectory,
        promises=promises,
        formulation=(
            f"{method_name}: time-optimal trapezoid per joint from the limits, sync = {sync} "
            f"({profile}), stopping at each of {n} waypoints (closed form)"
        ),
        solver="closed form (compiled per-joint profiles)",
        timings={"solve": time.perf_counter() - started},
        notes=notes,
    )


def refuse_unsupported(spec: TrajectorySpec) -> None:
    """Refuse what a stop-at-rest blend method cannot honour: motion at waypoints, jerk limits."""
    refuse_motion_at_waypoints(
        spec.method, spec.velocities, spec.accelerations, "starts and ends at rest"
    )
    refuse_unbounded_limit(spec.method, "jerk", spec.max_jerk, "acceleration")
