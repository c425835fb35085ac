"""Retargeting a running motion: keep it up to ``at``, then the fastest way to a new target.

The new trajectory is the old one's pieces up to ``at`` unchanged (the piece
containing ``at`` cut exactly there, its coefficients kept), followed by the
time-optimal motion (:func:`solvers.trajectory.time_optimal.time_optimal_two_state`,
``sync = "time"``) from the old motion's exact state at ``at`` (position,
velocity and acceleration, evaluated on the piece that ends there) to the new
target. A state at ``at`` outside the new limits is braked back within them
first.

Promises: the old state at ``at`` as boundary conditions on the piece that
starts there (so the certificate measures the jump of position, velocity and,
with a jerk limit, acceleration across ``at``), the target at the end, the
continuity the old motion itself had, and the limits over the whole new
trajectory (relaxed, with a note, only where the kept part or a brake exceeds
them).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition
from solvers.errors import InvalidInput
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory.result import MotionResult
from solvers.trajectory.time_optimal import JointLimits, State, time_optimal_two_state

__all__ = ["joined", "kept_part", "retarget", "state_at"]

FloatArray = NDArray[np.float64]

#: relative jump below which the old motion counts as continuous at a knot
CONTINUOUS = 1e-9


def kept_part(old: PiecewisePolynomial, at: float) -> tuple[FloatArray, FloatArray]:
    """The old pieces on ``[t_0, at]``: breakpoints ending at ``at``, coefficients unchanged."""
    breaks = old.breakpoints
    m = int(np.searchsorted(breaks, at, side="left"))  # breaks[m - 1] < at <= breaks[m]
    return np.append(breaks[:m], at), old.coefficients[:m]


def state_at(old: PiecewisePolynomial, at: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Position, velocity, acceleration at ``at`` on the piece that ends there (left values)."""
    breaks = old.breakpoints
    m = max(int(np.searchsorted(breaks, at, side="left")) - 1, 0)
    tau = at - breaks[m]
    c = old.coefficients[m]  # (dof, K)
    powers = np.arange(c.shape[1])
    values = []
    for d in range(3):
        factor = np.array([math.perm(int(k), d) for k in powers], dtype=float)
        exponent = np.maximum(powers - d, 0)
        values.append((c * factor * tau**exponent).sum(axis=1))
    return values[0], values[1], values[2]


def _continuity(old: PiecewisePolynomial, up_to: int) -> int:
    """The highest derivative order (<= ``up_to``) continuous at every interior knot."""
    if old.segments < 2:
        return up_to
    h = np.diff(old.breakpoints)[:-1]
    for d in range(up_to + 1):
        c = old.derivative(d).coefficients
        left = (c[:-1] * h[:, None, None] ** np.arange(c.shape[2])).sum(axis=2)
        right = c[1:, :, 0]
        scale = np.maximum(1.0, np.maximum(np.abs(left), np.abs(right)))
        if np.any(np.abs(left - right) > CONTINUOUS * scale):
            return d - 1
    return up_to


def _pad(coefficients: FloatArray, order: int) -> FloatArray:
    extra = order - coefficients.shape[2]
    return coefficients if extra <= 0 else np.pad(coefficients, ((0, 0), (0, 0), (0, extra)))


def joined(old: PiecewisePolynomial, at: float, tail: PiecewisePolynomial) -> PiecewisePolynomial:
    """The old motion's pieces up to ``at``, then ``tail`` (which starts at ``at``)."""
    kept_breaks, kept_coefficients = kept_part(old, at)
    order = max(kept_coefficients.shape[2], tail.coefficients.shape[2])
    return PiecewisePolynomial(
        np.concatenate([kept_breaks, tail.breakpoints[1:]]),
        np.concatenate([_pad(kept_coefficients, order), _pad(tail.coefficients, order)]),
    )


def retarget(
    old: PiecewisePolynomial, at: float, target: State, limits: JointLimits
) -> MotionResult:
    """The old motion up to ``at`` [s], then time-optimal to ``target`` within ``limits``."""
    if not old.start_time <= at <= old.end_time:
        raise InvalidInput(
            f"at = {at:.9g} s is outside the trajectory's time span "
            f"[{old.start_time:.9g}, {old.end_time:.9g}] s",
            loc=("at",),
            extras={"start_time": old.start_time, "end_time": old.end_time},
        )
    if target.position.size != old.dof:
        raise InvalidInput(
            f"target.position has {target.position.size} joints; the trajectory has {old.dof}",
            loc=("target", "position"),
        )
    position, velocity, acceleration = state_at(old, at)
    jerk_limited = limits.jerk_limited
    start = State(position, velocity, acceleration if jerk_limited else np.zeros(old.dof))
    new = time_optimal_two_state(start, target, limits, "time", t0=at)
    trajectory = joined(old, at, new.trajectory)
    kept = PiecewisePolynomial(*kept_part(old, at))
    notes = [f"kept the old motion on [{old.start_time:.9g}, {at:.9g}] s unchanged"]
    bounds = dict(new.promises.limits)
    for d, bound in list(bounds.items()):
        peaks, _ = kept.max_abs(d)
        over = peaks > bound
        if over.any():
            bounds[d] = np.maximum(bound, peaks)
            notes.append(
                f"the kept part exceeds the new limits on joint(s) {np.flatnonzero(over).tolist()}"
                f" ({('velocity', 'acceleration', 'jerk')[d - 1]}): their bound is its own peak"
            )
    continuity = min(_continuity(old, 2), new.promises.continuity_order)
    bc = BoundaryCondition
    at_state = [
        bc(at, j, d, float(value[j]), "the old motion's state at `at` (continuity across it)")
        for d, value in enumerate((position, velocity, acceleration)[: 3 if jerk_limited else 2])
        for j in range(old.dof)
    ]
    ends = [b for b in new.promises.boundary if b.time != at]
    promises = replace(
        new.promises, boundary=at_state + ends, continuity_order=continuity, limits=bounds
    )
    return replace(
        new,
        trajectory=trajectory,
        promises=promises,
        formulation="retarget: the old motion up to `at`, then " + new.formulation,
        notes=notes + new.notes,
        extras={**new.extras, "state_at": [position.tolist(), velocity.tolist()]},
    )
