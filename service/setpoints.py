"""Setpoints of a stored trajectory: re-evaluated from its coefficients at a rate.

The samples are the contract's (``t_0 + k / rate``, with ``t_M`` always last),
capped at ``settings.max_samples``; the table is JSON or CSV, one row a setpoint.
"""

from __future__ import annotations

import io
import json

import numpy as np
from fastapi.responses import JSONResponse

from schemas.setpoints import Duration, JointTrajectory, JointTrajectoryPoint
from service.storage import Storage, StoredMotion
from solvers.errors import TooLarge
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.sampling import Samples, sample, sample_times

__all__ = [
    "csv_header",
    "csv_table",
    "joint_trajectory",
    "joint_trajectory_response",
    "motion_of",
    "setpoint_times",
    "setpoints",
    "time_from_start",
]


def motion_of(stored: StoredMotion) -> PiecewisePolynomial:
    """The stored motion as a piecewise polynomial."""
    return PiecewisePolynomial(
        np.asarray(stored.breakpoints, dtype=float), np.asarray(stored.coefficients, dtype=float)
    )


def _rate_too_large(exc: TooLarge, trajectory: PiecewisePolynomial, rate: float) -> TooLarge:
    limit = exc.extras.get("limit")
    count = exc.extras.get("samples")
    return TooLarge(
        f"rate = {rate:g} Hz over {trajectory.duration:g} s gives {count} setpoints; "
        f"the cap is {limit} (max_samples); lower the rate",
        loc=("query", "rate"),
        extras=exc.extras,
    )


def setpoint_times(trajectory: PiecewisePolynomial, rate: float, max_samples: int) -> np.ndarray:
    """The setpoint times at ``rate`` [Hz]; a 413 naming ``rate`` past the cap."""
    try:
        return sample_times(trajectory.start_time, trajectory.end_time, rate, max_samples)
    except TooLarge as exc:
        raise _rate_too_large(exc, trajectory, rate) from exc


def setpoints(stored: StoredMotion, rate: float, max_samples: int) -> Samples:
    """Positions, velocities and accelerations at ``rate`` [Hz]."""
    trajectory = motion_of(stored)
    try:
        return sample(trajectory, rate, max_samples)
    except TooLarge as exc:
        raise _rate_too_large(exc, trajectory, rate) from exc


def csv_header(dof: int) -> str:
    """``t,q0,...,qd0,...,qdd0,...``."""
    names = ["t"]
    for prefix in ("q", "qd", "qdd"):
        names.extend(f"{prefix}{j}" for j in range(dof))
    return ",".join(names)


def csv_table(samples: Samples) -> str:
    """The setpoints as CSV with a header row; floats in their shortest exact form."""
    rows = np.column_stack([samples.t, samples.position, samples.velocity, samples.acceleration])
    rows = np.where(rows == 0.0, 0.0, rows)  # no -0
    out = io.StringIO()
    out.write(csv_header(samples.position.shape[1]) + "\n")
    for row in rows.tolist():
        out.write(",".join(map(repr, row)) + "\n")
    return out.getvalue()


def time_from_start(seconds: float) -> Duration:
    """``builtin_interfaces/Duration`` of ``seconds`` >= 0, nanoseconds rounded to nearest."""
    total = round(seconds * 1e9)
    return Duration(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def joint_trajectory(samples: Samples, joint_names: list[str] | None = None) -> JointTrajectory:
    """The setpoints as ROS 2 ``trajectory_msgs/JointTrajectory``, times from the first one."""
    dof = samples.position.shape[1]
    names = joint_names if joint_names and len(joint_names) == dof else None
    start = float(samples.t[0])
    points = [
        JointTrajectoryPoint(
            positions=samples.position[k].tolist(),
            velocities=samples.velocity[k].tolist(),
            accelerations=samples.acceleration[k].tolist(),
            time_from_start=time_from_start(float(samples.t[k]) - start),
        )
        for k in range(samples.t.size)
    ]
    return JointTrajectory(joint_names=names or [f"joint_{j}" for j in range(dof)], points=points)


def joint_trajectory_response(
    storage: Storage, trajectory_id: str, samples: Samples
) -> JSONResponse:
    """``format=joint_trajectory``: joint names from the stored answer when it has them."""
    body = json.loads(storage.trajectory_body(trajectory_id) or "{}")
    names = body.get("joint_names")
    message = joint_trajectory(samples, names if isinstance(names, list) else None)
    return JSONResponse(message.model_dump(mode="json"))
