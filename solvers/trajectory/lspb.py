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
    join,
    rest_to_rest,
    stop_promises,
)
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["blend_acceleration_of", "lspb", "refuse_blend_over_limit", "speed_over_limit"]

FloatArray = NDArray[np.float64]

#: Relative slack on ``a >= 4 |dq| / T^2`` so that the exact equality survives rounding.
_ROUNDING = 1e-12


def lspb(
    waypoints: FloatArray,
    times: FloatArray,
    blend_acceleration: FloatArray,
    max_velocity: FloatArray | None = None,
    max_acceleration: FloatArray | None = None,
) -> MotionResult:
    """LSPB through ``waypoints`` (N x dof) at ``times`` (N,), stopping at each waypoint.

    ``blend_acceleration`` [unit/s^2]: one magnitude per joint. The optional
    limits are checked here, where the evidence (the smallest duration for a
    speed limit) is known in closed form.
    """
    started = time.perf_counter()
    n, dof = waypoints.shape
    durations = np.diff(times)
    dq = np.diff(waypoints, axis=0)  # (N-1, dof)
    minimum = 4.0 * np.abs(dq) / durations[:, None] ** 2
    _refuse_slow_blends(dq, durations, minimum, blend_acceleration)
    refuse_blend_over_limit(blend_acceleration, max_acceleration)
    if max_velocity is not None:
        _refuse_fast_cruise(dq, durations, blend_acceleration, max_velocity)
    per_joint: list[JointPieces] = []
    for j in range(dof):
        per_joint.append(
            join(
                [
                    rest_to_rest(
                        float(waypoints[k, j]),
                        float(waypoints[k + 1, j]),
                        float(times[k]),
                        float(times[k + 1]),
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
            float(minimum[k, j]),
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


def refuse_blend_over_limit(
    blend_acceleration: FloatArray, max_acceleration: FloatArray | None
) -> None:
    """A blend acceleration (per joint, or N x dof) above ``limits.acceleration`` is refused."""
    if max_acceleration is None:
        return
    over = np.argwhere(np.atleast_2d(blend_acceleration) > max_acceleration * (1.0 + _ROUNDING))
    if not over.size:
        return
    i, j = (int(x) for x in over[0])
    per_point = blend_acceleration.ndim == 2
    value = float(blend_acceleration[i, j] if per_point else blend_acceleration[j])
    name = f"blend_acceleration[{i}][{j}]" if per_point else f"blend_acceleration[{j}]"
    raise Infeasible(
        f"{name} = {value:.6g} exceeds limits.acceleration[{j}] = {max_acceleration[j]:.6g}",
        loc=("blend_acceleration", i, j) if per_point else ("blend_acceleration", j),
        extras={"joint": j, "limit": float(max_acceleration[j])},
    )


def _refuse_fast_cruise(
    dq: FloatArray, durations: FloatArray, acceleration: FloatArray, max_velocity: FloatArray
) -> None:
    """Cruise speed ``a t_b`` above ``limits.velocity``: refuse with the shortest fitting time.

    With the blend acceleration fixed, the cruise speed ``a t_b`` falls as the
    duration grows and equals ``v`` at ``T = |dq| / v + v / a``.
    """
    distance = np.abs(dq)
    a_t = acceleration[None, :] * durations[:, None]
    disc = np.maximum(a_t**2 - 4.0 * acceleration[None, :] * distance, 0.0)
    cruise = 2.0 * acceleration[None, :] * distance / (a_t + np.sqrt(disc))
    over = np.argwhere(cruise > max_velocity[None, :] * (1.0 + 1e-9))
    if not over.size:
        return
    k, j = (int(x) for x in over[0])
    v, a = float(max_velocity[j]), float(acceleration[j])
    needed = float(distance[k, j]) / v + v / a
    raise speed_over_limit(
        j,
        k,
        float(cruise[k, j]),
        v,
        f"cruises in segment {k} ({durations[k]:.6g} s); with blend_acceleration[{j}] = "
        f"{a:.6g} that segment needs at least {needed:.6g} s",
        minimum_duration=needed,
    )


def speed_over_limit(
    joint: int, segment: int, speed: float, limit: float, how: str, **extras: object
) -> Infeasible:
    """The refusal of a speed above ``limits.velocity[joint]``, with its evidence."""
    return Infeasible(
        f"joint {joint} reaches |velocity| = {speed:.6g} > limits.velocity[{joint}] = "
        f"{limit:.6g}: it {how}",
        loc=("limits", "velocity", joint),
        extras={
            "joint": joint,
            "segment": segment,
            "quantity": "velocity",
            "peak": speed,
            "limit": limit,
            **extras,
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
