"""Timing of joint via points: linear at the joints' top speeds, or a smooth spline.

``linear`` (the course's algorithm, the engine's ``linear`` method): segment
``k`` lasts ``T_k = max_i |dq_i| / w_i,max`` (rounded up to whole command
periods when a ``sample_rate`` is given) and every joint moves at constant
speed; the slowest joint runs at its limit, the velocity jumps at the via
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

from solvers.kinematics import JointLimits
from solvers.trajectory import MotionResult
from solvers.trajectory.linear import linear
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


def _linear(via_q: FloatArray, limits: JointLimits, sample_rate: float) -> MotionResult:
    motion = linear(via_q, limits.velocity, sample_rate)
    promises = replace(motion.promises, position_bounds=(limits.lower, limits.upper))
    return replace(motion, promises=promises)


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


def joint_timing(
    via_q: FloatArray, limits: JointLimits, timing: str, sample_rate: float = 0.0
) -> MotionResult:
    """Time the via points (rows of ``via_q``) with ``timing`` from :data:`TIMINGS`.

    ``linear`` is the engine's course algorithm: with ``sample_rate`` > 0 each
    segment takes ``m = ceil(T_seg * sample_rate)`` whole command periods, so
    the samples are exactly the controller's commands.
    """
    if timing == "linear":
        return _linear(via_q, limits, sample_rate)
    return _smooth(via_q, limits, timing)
