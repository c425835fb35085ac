"""Setpoints of a stored trajectory: re-evaluated from its coefficients at a rate.

The samples are the contract's (``t_0 + k / rate``, with ``t_M`` always last),
capped at ``settings.max_samples``; the table is JSON or CSV, one row a setpoint.
"""

from __future__ import annotations

import io

import numpy as np

from service.storage import StoredMotion
from solvers.errors import TooLarge
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.sampling import Samples, sample, sample_times

__all__ = ["csv_header", "csv_table", "motion_of", "setpoint_times", "setpoints"]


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
