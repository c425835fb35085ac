"""Linear segments with parabolic blends (LSPB, 拋物線與直線混合補間法).

With a time: every segment between consecutive waypoints is a rest-to-rest
move of ``dq`` in ``T`` with the blend acceleration ``a`` of its joint,

    t_b = T / 2 - sqrt(a^2 T^2 - 4 a |dq|) / (2 a),

feasible only for ``a >= 4 |dq| / T^2`` (else :class:`Infeasible` with that
minimum); equality gives two parabolas, a larger ``a`` parabola-line-parabola.
The blend acceleration comes from ``blend_acceleration`` or, when that is not
given, from ``limits.acceleration``.

Without a time: the time-optimal trapezoid (triangle) of the velocity and
acceleration limits, i.e. :func:`solvers.trajectory.ptp.ptp`.
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import FeasibilityCondition, Promises
from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory._blends import (
    JointPieces,
    assemble,
    designed_acceleration_limit,
    join,
    minimum_blend_acceleration,
    rest_to_rest,
    stop_promises,
)
from solvers.trajectory._result import MotionResult
from solvers.trajectory.planner import TrajectorySpec, register_method
from solvers.trajectory.ptp import ptp, require_limits

__all__ = ["blend_acceleration_of", "lspb"]

FloatArray = NDArray[np.float64]

#: Relative slack on ``a >= 4 |dq| / T^2`` so that the exact equality survives rounding.
_ROUNDING = 1e-12


def lspb(waypoints: FloatArray, times: FloatArray, blend_acceleration: FloatArray) -> MotionResult:
    """LSPB through ``waypoints`` (N x dof) at ``times`` (N,), stopping at each waypoint.

    ``blend_acceleration`` [unit/s^2]: one magnitude per joint.
    """
    started = time.perf_counter()
    n, dof = waypoints.shape
    durations = np.diff(times)
    dq = np.diff(waypoints, axis=0)  # (N-1, dof)
    minimum = 4.0 * np.abs(dq) / durations[:, None] ** 2
    _refuse_slow_blends(dq, durations, minimum, blend_acceleration)
    per_joint: list[JointPieces] = []
    for j in range(dof):
        per_joint.append(
            join(
                [
                    rest_to_rest(
                        float(waypoints[k, j]),
                        float(waypoints[k + 1, j]),
                        float(times[k]),
                        float(durations[k]),
                        float(blend_acceleration[j]),
                    )
                    for k in range(n - 1)
                ]
            )
        )
    boundary, vias = stop_promises(waypoints, times)
    feasibility = [
        FeasibilityCondition(
            "blend_acceleration",
            float(minimum_blend_acceleration(float(dq[k, j]), float(durations[k]))),
            float(blend_acceleration[j]),
            ">=",
            joint=j,
            segment=k,
            note="a >= 4 |dq| / t^2",
        )
        for k in range(n - 1)
        for j in range(dof)
    ]
    promises = Promises(
        boundary=boundary,
        vias=vias,
        continuity_order=1,
        limits={2: np.asarray(blend_acceleration, dtype=float)},
        feasibility=feasibility,
    )
    return MotionResult(
        trajectory=assemble(per_joint),
        promises=promises,
        formulation=(
            "lspb: parabola-line-parabola per segment from the time and the blend "
            f"acceleration, stopping at each of {n} waypoints (closed form)"
        ),
        solver="closed form",
        timings={"solve": time.perf_counter() - started},
    )


def _refuse_slow_blends(
    dq: FloatArray, durations: FloatArray, minimum: FloatArray, acceleration: FloatArray
) -> None:
    """Raise :class:`Infeasible` naming the first joint whose blend cannot fit."""
    short = minimum > acceleration[None, :] * (1.0 + _ROUNDING)
    if not short.any():
        return
    k, j = (int(i) for i in np.argwhere(short)[0])
    where = f" in segment {k} (waypoints {k} -> {k + 1})" if dq.shape[0] > 1 else ""
    detail = (
        f"blend_acceleration[{j}] = {acceleration[j]:.6g} is below the minimum "
        f"{minimum[k, j]:.6g} for a {abs(dq[k, j]):.6g} rad move in {durations[k]:.6g} s{where}"
    )
    raise Infeasible(
        detail,
        loc=("blend_acceleration", j),
        extras={
            "minimum_acceleration": minimum.max(axis=0).tolist(),
            "joint": j,
            "segment": k,
        },
    )


def blend_acceleration_of(spec: TrajectorySpec) -> FloatArray:
    """The blend accelerations of a timed request: ``blend_acceleration``, else the limit."""
    if spec.blend_acceleration is not None:
        return spec.blend_acceleration
    if spec.max_acceleration is not None:
        return spec.max_acceleration
    raise InvalidInput(
        f"method {spec.method!r} with times needs blend_acceleration (one magnitude per joint) "
        "or limits.acceleration",
        loc=("blend_acceleration",),
    )


@register_method("lspb")
def _lspb(spec: TrajectorySpec) -> MotionResult:
    if spec.times is None and spec.durations is None:
        velocity, acceleration = require_limits(spec)
        return ptp(spec.waypoints, velocity, acceleration, spec.sync, method_name="lspb")
    acceleration = blend_acceleration_of(spec)
    if acceleration.ndim != 1:
        raise InvalidInput(
            "method 'lspb' takes one blend_acceleration per joint; per-waypoint blend "
            "accelerations (N x dof) are for method 'multi_lspb'",
            loc=("blend_acceleration",),
        )
    result = lspb(spec.waypoints, spec.absolute_times(), acceleration)
    return designed_acceleration_limit(result, spec.max_acceleration)
