"""Parabolic blends for one joint, and assembling joints into one trajectory.

A rest-to-rest LSPB move of ``dq`` in ``T`` seconds with blend acceleration
``a`` accelerates for ``t_b``, cruises at ``a t_b`` and decelerates for ``t_b``:

    t_b = T / 2 - sqrt(a^2 T^2 - 4 a |dq|) / (2 a) = 2 |dq| / (a T + sqrt(a^2 T^2 - 4 a |dq|))

(the second form has no cancellation). It exists only for ``a >= 4 |dq| / T^2``;
at equality the cruise vanishes and the move is two parabolas.

Every piece here is one joint: ``(breakpoints (M+1,), coefficients (M, 3))``,
absolute times [s], local-time coefficients in ascending powers.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, ViaPoint
from solvers.errors import TooLarge
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory.result import MotionResult

__all__ = [
    "MAX_PIECES",
    "JointPieces",
    "assemble",
    "blend_time",
    "designed_acceleration_limit",
    "hold",
    "join",
    "rest_to_rest",
    "stop_promises",
]

FloatArray = NDArray[np.float64]
JointPieces = tuple[FloatArray, FloatArray]

#: Most segments x joints in one answer (each polynomial is also certified).
MAX_PIECES = 50_000
#: Largest velocity change [unit/s] that merging two nearly equal knots may cause.
_MERGE_VELOCITY_ERROR = 1e-13
#: A cruise shorter than this fraction of the move is dropped (two parabolas).
_CRUISE_FRACTION = 1e-9


def blend_time(distance: float, duration: float, acceleration: float) -> float:
    """Blend time ``t_b`` [s] of a rest-to-rest move (the caller checks feasibility).

    A discriminant that rounding made slightly negative is taken as zero (two parabolas).
    """
    d = abs(distance)
    if d == 0.0:
        return 0.0
    a = abs(acceleration)
    disc = max((a * duration) ** 2 - 4.0 * a * d, 0.0)
    return 2.0 * d / (a * duration + math.sqrt(disc))


def hold(position: float, start: float, end: float) -> JointPieces:
    """Stand still at ``position`` from ``start`` to ``end`` [s]."""
    return np.array([start, end]), np.array([[position, 0.0, 0.0]])


def rest_to_rest(
    start_position: float, end_position: float, start: float, end: float, acceleration: float
) -> JointPieces:
    """Parabola-line-parabola (or two parabolas) from rest at ``start`` to rest at ``end`` [s].

    The knots are exactly ``start`` and ``end`` (a neighbouring move shares them).

    The last parabola is written backwards from the goal over the *stored*
    knot interval (the float difference of its breakpoints, not ``t_b``), so
    the goal is reached at rest to rounding of the coefficients even when
    ``a`` is large and the absolute times are not small; the rounding of the
    knots then only shows where the speed is large and tolerances scale with it.
    """
    dq = end_position - start_position
    duration = end - start
    if dq == 0.0:
        return hold(start_position, start, end)
    tb = blend_time(dq, duration, acceleration)
    signed = math.copysign(abs(acceleration), dq)
    if duration - 2.0 * tb <= _CRUISE_FRACTION * duration:
        tb = 0.5 * duration  # a >= 4 |dq| / T^2 to rounding: the parabolas meet at T / 2
        breaks = np.array([start, start + tb, end])
    else:
        breaks = np.array([start, start + tb, end - tb, end])
    last = float(breaks[-1] - breaks[-2])
    rows = [[start_position, 0.0, 0.5 * signed]]
    if breaks.size == 4:
        rows.append([start_position + 0.5 * signed * tb**2, signed * tb, 0.0])
    rows.append([end_position - 0.5 * signed * last**2, signed * last, -0.5 * signed])
    return breaks, np.array(rows)


def join(pieces: Sequence[JointPieces]) -> JointPieces:
    """Concatenate consecutive pieces of one joint (each starts where the last ended)."""
    breaks = np.concatenate([pieces[0][0]] + [b[1:] for b, _ in pieces[1:]])
    coeffs = np.concatenate([c for _, c in pieces], axis=0)
    return breaks, coeffs


def assemble(per_joint: Sequence[JointPieces]) -> PiecewisePolynomial:
    """One trajectory (3 coefficients per piece) from every joint's own pieces.

    The knots of all joints are merged (see :func:`_merged_knots`); each
    joint's parabola is re-expanded at every knot, ``c0 + c1 s + c2 s^2,
    c1 + 2 c2 s, c2``. Refuses (413) an answer with more than
    :data:`MAX_PIECES` segments times joints.
    """
    knots = _merged_knots(per_joint)
    pieces = (knots.size - 1) * len(per_joint)
    if pieces > MAX_PIECES:
        raise TooLarge(
            f"the answer would have {knots.size - 1} segments (every joint's blend knots "
            f"merged) x {len(per_joint)} joints = {pieces} polynomials; the cap is {MAX_PIECES}: "
            "send fewer waypoints or joints per request",
            loc=("waypoints",),
            extras={"limit": MAX_PIECES, "polynomials": pieces},
        )
    starts = knots[:-1]
    mids = 0.5 * (knots[:-1] + knots[1:])
    # the midpoint of two adjacent floats is one of them: then the interval is the piece
    # that starts at (or before) its start, not the one that starts at its end
    mids = np.where(mids < knots[1:], mids, starts)
    out = np.zeros((starts.size, len(per_joint), 3))
    for j, (breaks, coeffs) in enumerate(per_joint):
        c = np.zeros((coeffs.shape[0], 3))
        c[:, : coeffs.shape[1]] = coeffs
        seg = np.clip(np.searchsorted(breaks, mids, side="right") - 1, 0, c.shape[0] - 1)
        shift = starts - breaks[seg]
        c0, c1, c2 = c[seg, 0], c[seg, 1], c[seg, 2]
        out[:, j, 0] = c0 + shift * (c1 + shift * c2)
        out[:, j, 1] = c1 + 2.0 * shift * c2
        out[:, j, 2] = c2
    return PiecewisePolynomial(knots, out)


def _merged_knots(per_joint: Sequence[JointPieces]) -> FloatArray:
    """Every joint's knots in one sorted list, rounding twins merged only where it is harmless.

    Knots that are equal in exact arithmetic but were computed differently
    (``t0 + t_b`` and ``t1 - t_b``) differ by an ulp or two. Merging two knots
    ``gap`` apart evaluates some joint's parabola up to ``gap`` beyond its own
    knot, which changes its velocity by at most ``2 * max |a| * gap``; knots are
    merged only while that stays below ``_MERGE_VELOCITY_ERROR``.
    """
    peak = max(float(np.max(np.abs(c[:, 2]), initial=0.0)) for _, c in per_joint)
    all_knots = np.unique(np.concatenate([b for b, _ in per_joint]))
    end = max(float(b[-1]) for b, _ in per_joint)
    merged = [float(all_knots[0])]
    for t in all_knots[1:]:
        if 4.0 * peak * (t - merged[-1]) > _MERGE_VELOCITY_ERROR:
            merged.append(float(t))
    if len(merged) == 1:
        merged.append(end)
    merged[-1] = end
    return np.asarray(merged)


def stop_promises(
    waypoints: FloatArray, times: FloatArray
) -> tuple[list[BoundaryCondition], list[ViaPoint]]:
    """Promises of a motion that stops at every waypoint at its time.

    Positions at both ends, zero velocity at every waypoint, and the interior
    waypoints as via points; all from the request's waypoints and the times.
    """
    n, dof = waypoints.shape
    boundary: list[BoundaryCondition] = []
    for j in range(dof):
        boundary.append(BoundaryCondition(float(times[0]), j, 0, float(waypoints[0, j])))
        boundary.append(BoundaryCondition(float(times[-1]), j, 0, float(waypoints[-1, j])))
        for i in range(n):
            note = None if i in (0, n - 1) else "stops at every waypoint"
            boundary.append(BoundaryCondition(float(times[i]), j, 1, 0.0, note))
    vias = [
        ViaPoint(float(times[i]), j, float(waypoints[i, j]))
        for i in range(1, n - 1)
        for j in range(dof)
    ]
    return boundary, vias


def designed_acceleration_limit(
    result: MotionResult, max_acceleration: FloatArray | None
) -> MotionResult:
    """Promise the tighter of the designed blend acceleration and the request's limit.

    The planner only adds a request limit the method did not state itself, so a
    method that states its blend acceleration must fold the request's in.
    """
    designed = result.promises.limits.get(2)
    if designed is None or max_acceleration is None:
        return result
    limits = dict(result.promises.limits)
    limits[2] = np.minimum(designed, max_acceleration)
    return replace(result, promises=replace(result.promises, limits=limits))
