"""Timing of joint via points: linear at the joints' top speeds, or a smooth spline.

``linear`` (the course's algorithm): segment ``k`` lasts
``T_k = max_i |dq_i| / w_i,max`` and every joint moves at constant speed; the
slowest-to-arrive joint runs at its limit, the velocity jumps at the via
points (continuity of position only; no acceleration limit applies).

``cubic`` / ``quintic``: the engine's C2 cubic spline or C4 quintic spline
(``via_velocities = 'continuous_acceleration'``, rest at both ends) through
the via points at the linear times, then every time stretched by
``k = max(1, max_i vpeak_i / w_i, sqrt(max_i apeak_i / a_i))``. A spline that
starts and ends at rest scales exactly: its velocity by ``1/k``, its
acceleration by ``1/k^2``, so the stretched spline meets both limits.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, Promises
from solvers.kinematics import JointLimits
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory._result import MotionResult
from solvers.trajectory.polynomial import cubic, quintic

__all__ = ["TIMINGS", "joint_timing", "linear_durations"]

FloatArray = NDArray[np.float64]

TIMINGS = ("linear", "cubic", "quintic")

#: Shortest segment duration [s] (a via point that does not move the joints).
MIN_SEGMENT_DURATION = 1e-6


def linear_durations(via_q: FloatArray, velocity: FloatArray) -> FloatArray:
    """``T_k = max_i |q_i(k+1) - q_i(k)| / w_i,max`` per segment [s] (at least 1 us)."""
    delta = np.abs(np.diff(via_q, axis=0))
    return np.asarray(
        np.maximum(np.max(delta / velocity, axis=1), MIN_SEGMENT_DURATION), dtype=float
    )


def _linear(via_q: FloatArray, limits: JointLimits) -> MotionResult:
    durations = linear_durations(via_q, limits.velocity)
    delta = np.diff(via_q, axis=0)
    coefficients = np.stack([via_q[:-1], delta / durations[:, None]], axis=2)
    breakpoints = np.concatenate([[0.0], np.cumsum(durations)])
    dof = via_q.shape[1]
    boundary = [
        BoundaryCondition(float(t), j, 0, float(via_q[i, j]))
        for i, t in ((0, 0.0), (via_q.shape[0] - 1, float(breakpoints[-1])))
        for j in range(dof)
    ]
    return MotionResult(
        trajectory=PiecewisePolynomial(breakpoints, coefficients),
        promises=Promises(
            boundary=boundary,
            continuity_order=0,
            limits={1: limits.velocity},
            position_bounds=(limits.lower, limits.upper),
        ),
        formulation="joint-linear between via points, T_k = max_i |dq_i| / w_i,max",
        solver="closed form",
    )


def _spline(via_q: FloatArray, times: FloatArray, method: str) -> MotionResult:
    if method == "cubic":
        return cubic(via_q, times, None, "continuous_acceleration")
    return quintic(via_q, times, None, None, "continuous_acceleration")


def _smooth(via_q: FloatArray, limits: JointLimits, method: str) -> MotionResult:
    durations = linear_durations(via_q, limits.velocity)
    times = np.concatenate([[0.0], np.cumsum(durations)])
    first = _spline(via_q, times, method)
    v_peak, _ = first.trajectory.max_abs(1)
    a_peak, _ = first.trajectory.max_abs(2)
    stretch = max(
        1.0,
        float(np.max(v_peak / limits.velocity)),
        math.sqrt(float(np.max(a_peak / limits.acceleration))),
    )
    motion = first if stretch == 1.0 else _spline(via_q, times * stretch, method)
    promises = replace(
        motion.promises,
        limits={1: limits.velocity, 2: limits.acceleration},
        position_bounds=(limits.lower, limits.upper),
    )
    notes = [f"times stretched by {stretch:.6g} to meet the velocity/acceleration limits"]
    return replace(motion, promises=promises, notes=[*motion.notes, *notes])


def joint_timing(via_q: FloatArray, limits: JointLimits, timing: str) -> MotionResult:
    """Time the via points (rows of ``via_q``) with ``timing`` from :data:`TIMINGS`."""
    if timing == "linear":
        return _linear(via_q, limits)
    return _smooth(via_q, limits, timing)
