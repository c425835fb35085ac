"""Linear interpolation in joint space (直線補間), the course's algorithm.

For each segment the slowest joint sets the time, ``T_seg = max_i |dq_i| / w_i,max``
(``limits.velocity``), and the controller gets ``m = ceil(T_seg * sample_rate)``
commands (at least one); the n-th is ``q_start + n dq / m``. The answer is the
piecewise-linear trajectory through the waypoints with segment times
``m / sample_rate``, so the ``samples`` at ``sample_rate`` are exactly those
commands. Without a ``sample_rate`` the segment times are ``T_seg`` itself.
With ``times``/``durations`` the segments take the given times instead.

The velocity jumps at every waypoint (continuity order 0): the certificate
promises positions only, and an acceleration limit cannot be met.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, FeasibilityCondition, Promises, ViaPoint
from solvers.errors import InvalidInput
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory.result import MotionResult

__all__ = ["command_steps", "linear", "linear_at_times"]

FloatArray = NDArray[np.float64]

#: ``T_seg * sample_rate`` within this of an integer counts as that integer (rounding).
_STEP_ROUNDING = 1e-9


def command_steps(segment_time: float, sample_rate: float) -> int:
    """Commands of one segment: ``m = ceil(T_seg * sample_rate)``, at least 1."""
    return max(1, math.ceil(segment_time * sample_rate - _STEP_ROUNDING))


def linear(
    waypoints: FloatArray, max_velocity: FloatArray, sample_rate: float = 0.0
) -> MotionResult:
    """The course's linear interpolation from the velocity limits [unit/s], starting at t = 0."""
    started = time.perf_counter()
    dq = np.diff(waypoints, axis=0)
    segment_times = np.max(np.abs(dq) / max_velocity[None, :], axis=1)  # T_seg, (N-1,)
    feasibility: list[FeasibilityCondition] = []
    notes: list[str] = []
    if sample_rate > 0:
        steps = np.array([command_steps(float(t), sample_rate) for t in segment_times], dtype=float)
        breakpoints = np.concatenate([[0.0], np.cumsum(steps) / sample_rate])
        feasibility = [
            FeasibilityCondition(
                "command_steps",
                float(segment_times[k] * sample_rate),
                float(steps[k]),
                ">=",
                segment=k,
                note="m = ceil(T_seg * sample_rate) >= T_seg * sample_rate (at least 1)",
            )
            for k in range(steps.size)
        ]
        notes.append(
            "commands per segment: "
            + ", ".join(str(int(m)) for m in steps)
            + f" at {sample_rate:g} Hz"
        )
    else:
        if np.any(segment_times == 0.0):
            k = int(np.flatnonzero(segment_times == 0.0)[0])
            raise InvalidInput(
                f"waypoints[{k + 1}] equals waypoints[{k}]: without a sample_rate that segment "
                "has no duration; give sample_rate (one command at least) or drop the repeat",
                loc=("waypoints", k + 1),
            )
        breakpoints = np.concatenate([[0.0], np.cumsum(segment_times)])
        notes.append("no sample_rate: segment times are T_seg = max_i |dq_i| / w_i,max exactly")
    result = linear_at_times(waypoints, breakpoints)
    promises = result.promises
    return MotionResult(
        trajectory=result.trajectory,
        promises=Promises(
            boundary=promises.boundary,
            vias=promises.vias,
            continuity_order=0,
            limits={1: np.asarray(max_velocity, dtype=float)},
            feasibility=feasibility,
        ),
        formulation="linear: T_seg = max_i |dq_i| / w_i,max, m = ceil(T_seg * sample_rate) "
        "commands q_start + n dq / m (closed form)",
        solver="closed form",
        timings={"solve": time.perf_counter() - started},
        notes=[*notes, "velocity is discontinuous at the waypoints (continuity order 0)"],
    )


def linear_at_times(waypoints: FloatArray, times: FloatArray) -> MotionResult:
    """Straight segments through ``waypoints`` (N x dof) at ``times`` (N,) [s]."""
    started = time.perf_counter()
    n, dof = waypoints.shape
    h = np.diff(times)
    slopes = np.diff(waypoints, axis=0) / h[:, None]
    coefficients = np.stack([waypoints[:-1], slopes], axis=2)  # (N-1, dof, 2)
    trajectory = PiecewisePolynomial(times, coefficients)
    boundary = [
        BoundaryCondition(float(times[i]), j, 0, float(waypoints[i, j]))
        for i in (0, n - 1)
        for j in range(dof)
    ]
    vias = [
        ViaPoint(float(times[i]), j, float(waypoints[i, j]))
        for i in range(1, n - 1)
        for j in range(dof)
    ]
    return MotionResult(
        trajectory=trajectory,
        promises=Promises(boundary=boundary, vias=vias, continuity_order=0),
        formulation="linear: straight segments at the given times (closed form)",
        solver="closed form",
        timings={"solve": time.perf_counter() - started},
        notes=["velocity is discontinuous at the waypoints (continuity order 0)"],
    )
