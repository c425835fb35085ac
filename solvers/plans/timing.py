"""Timing a geometric path, and the clearance of the continuous motion.

:func:`time_polyline` puts a C2 cubic spline through the points (rest at both
ends, segment durations proportional to the chord lengths) and stretches time
exactly onto the limits: with rest at both ends the spline over durations
``s h`` is ``q(t / s)``, so velocity scales by ``1 / s`` and acceleration by
``1 / s^2``; the smallest ``s`` meeting every limit is
``max_j max(peak_v_j / v_max_j, sqrt(peak_a_j / a_max_j))``.

:func:`motion_clearance` bounds the clearance of the continuous motion from
below: between samples ``dt`` apart the motion stays within
``max|q''| dt^2 / 8`` of the straight chord (``max|q''|`` exact, from the
derivative roots), and the clearance of the robot swept along each chord is
exact; their difference is a guaranteed lower bound, not an estimate.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, CheckResult, ViaPoint
from solvers.errors import InvalidInput
from solvers.trajectory import MotionResult, PiecewisePolynomial
from solvers.trajectory.parts import bernstein_matrix, stretched
from solvers.trajectory.polynomial import cubic

__all__ = ["CLEARANCE_TOLERANCE", "REFUTED", "dedupe_points", "motion_clearance", "time_polyline"]

FloatArray = NDArray[np.float64]

#: Relative tolerance of the clearance check (of ``max(1, required)``).
CLEARANCE_TOLERANCE = 1e-9
#: How the note of a check refuted by one configuration of the motion begins.
REFUTED = "the motion passes a configuration"


def dedupe_points(points: FloatArray) -> FloatArray:
    """Drop points within 1e-12 of the previous kept one; the last point stays exact."""
    keep = [0]
    for i in range(1, points.shape[0]):
        if np.linalg.norm(points[i] - points[keep[-1]]) > 1e-12:
            keep.append(i)
    if keep[-1] != points.shape[0] - 1:
        keep[-1] = points.shape[0] - 1  # the goal itself, exactly
    return points[keep]


def time_polyline(
    points: FloatArray, max_velocity: FloatArray, max_acceleration: FloatArray
) -> MotionResult:
    """A rest-to-rest C2 spline through ``points`` (n x k) that meets both limits exactly."""
    pts = dedupe_points(np.asarray(points, dtype=float))
    if pts.shape[0] < 2:
        raise InvalidInput("start and goal coincide: there is no motion to time", loc=("goal",))
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    nominal = float(np.min(max_velocity))
    times = np.concatenate([[0.0], np.cumsum(chords / nominal)])
    first = cubic(pts, times, None, "continuous_acceleration")
    peak_v, _ = first.trajectory.max_abs(1)
    peak_a, _ = first.trajectory.max_abs(2)
    stretch = max(
        float(np.max(peak_v / max_velocity)), float(np.sqrt(np.max(peak_a / max_acceleration)))
    )
    stretch *= 1.0 + 1e-9
    # the same spline over times * stretch, in closed form: q(t / stretch)
    boundary = [
        BoundaryCondition(b.time * stretch, b.joint, b.derivative, b.value / stretch**b.derivative)
        for b in first.promises.boundary
    ]
    vias = [ViaPoint(v.time * stretch, v.joint, v.value) for v in first.promises.vias]
    promises = replace(
        first.promises,
        boundary=boundary,
        vias=vias,
        limits={1: np.asarray(max_velocity, dtype=float), 2: np.asarray(max_acceleration, float)},
    )
    return replace(
        first,
        trajectory=stretched(first.trajectory, stretch),
        promises=promises,
        formulation="C2 cubic spline through the smoothed path, chord-length times stretched "
        f"exactly onto the limits (factor {stretch:.6g})",
        notes=[f"{pts.shape[0]} spline knots"],
    )


def motion_clearance(
    trajectory: PiecewisePolynomial,
    piece_clearance: Callable[[FloatArray], FloatArray],
    required: float,
    *,
    resolution: float,
    deviation_weights: FloatArray,
    max_samples: int = 20_000,
    tolerance: float = CLEARANCE_TOLERANCE,
    settle: float = 0.0,
    refute: Callable[[FloatArray, float], tuple[int, float] | None] | None = None,
) -> tuple[CheckResult, float]:
    """Guaranteed lower bound on the clearance along the whole motion.

    The motion is sampled at ``count`` equally spaced times; ``piece_clearance``
    gives the exact clearance of the robot swept along each straight piece of
    the sampled polyline. Between two samples ``dt`` apart every coordinate
    stays within ``max |q_j''| dt^2 / 8`` of the chord (the interpolation
    error of a C2 function), and a robot point moves at most
    ``sum_j w_j |q_j - chord_j|`` for ``deviation_weights`` ``w`` (1 for x and
    y, the robot's reach for a heading); that bound is subtracted.
    ``resolution`` [m] is the largest position step between samples; the
    first try takes 1/16 of those samples, and 4x more while the bound fails by
    no more than the chords' deviation, or passes with a deviation above
    ``settle`` [m] (0: the bound is always the one at ``resolution``).

    ``refute(positions, floor)``, when given, is asked first (and again in every
    finer round) about the sampled configurations themselves: an index and
    the exact clearance of one that
    keeps less than ``floor``, or None. The motion passes through that
    configuration, so no bound can reach the requirement: the check fails
    at once (``actual`` is that configuration's clearance, an upper bound of
    the motion's smallest), without the swept chords.
    """
    weights = np.asarray(deviation_weights, dtype=float)
    k = weights.size
    floor = required - tolerance * max(1.0, required)
    peaks_v, _ = trajectory.max_abs(1)
    peaks_a, _ = trajectory.max_abs(2)
    speed_bound = float(np.sum(weights * peaks_v[:k]))
    bend = float(np.sum(weights * peaks_a[:k]))
    finest = 2
    if speed_bound > 0.0:
        finest = max(2, math.ceil(trajectory.duration * speed_bound / resolution) + 1)
    finest = min(finest, max_samples)
    # coarse first: a bound that passes is proven at any sampling; one that fails, but not
    # by more than the chords' deviation, is refined (4x the samples) up to ``resolution``
    count = min(finest, max(2, finest // 16))
    t, positions = _samples(trajectory, count, k)
    hit = refute(positions, floor) if refute is not None else None
    if hit is not None:
        return _refuted(required, tolerance, float(t[hit[0]]), hit[1])
    straight = _along_pieces(trajectory, piece_clearance, weights, settle)
    if straight is not None and straight[0] >= floor:
        bound, at, off = straight
        note = (
            f"proven lower bound over the continuous motion: each of its "
            f"{trajectory.segments} segments stays within {off:.3g} m of one straight piece "
            "(the range of its path parameter from Bernstein coefficients), whose swept "
            "clearance is exact; the smallest, less that distance"
        )
        return _clearance_check(required, tolerance, bound, at, note), bound
    while True:
        dt = float(np.max(np.diff(t)))
        gaps = np.asarray(piece_clearance(positions), dtype=float)
        deviation = bend * dt**2 / 8.0
        passes = float(np.min(gaps)) - deviation >= floor
        # the motion passes within ``deviation`` of each chord's nearest point: below the
        # floor there, no finer sampling can prove it
        hopeless = float(np.min(gaps)) + deviation < floor
        if (passes and deviation <= settle) or hopeless or count >= finest:
            break
        count = min(finest, 4 * count)
        t, positions = _samples(trajectory, count, k)
        hit = refute(positions, floor) if refute is not None else None
        if hit is not None:
            return _refuted(required, tolerance, float(t[hit[0]]), hit[1])
    worst = int(np.argmin(gaps))
    bound = float(gaps[worst]) - deviation
    note = (
        f"proven lower bound over the continuous motion: smallest clearance of the "
        f"{t.size - 1} swept chords between samples ({gaps[worst]:.6g} m) minus the largest "
        f"deviation from a chord, max|q''| dt^2 / 8 = {deviation:.3g} m"
    )
    return _clearance_check(required, tolerance, bound, float(t[worst]), note), bound


def _samples(trajectory: PiecewisePolynomial, count: int, k: int) -> tuple[FloatArray, FloatArray]:
    """``count`` uniform sample times plus every breakpoint (no chord straddles a knot)."""
    t = np.union1d(
        np.linspace(trajectory.start_time, trajectory.end_time, count), trajectory.breakpoints
    )
    return t, trajectory.evaluate(t)[:, :k]


def _along_pieces(
    trajectory: PiecewisePolynomial,
    piece_clearance: Callable[[FloatArray], FloatArray],
    weights: FloatArray,
    settle: float,
) -> tuple[float, float, float] | None:
    """A lower bound for a motion whose every segment runs along one straight piece, or None.

    Segment ``m`` is ``q(tau) = q_0 + sigma(tau) d + e(tau)`` with ``d`` its
    displacement, ``sigma_p = c_p . d / |d|^2`` and ``e`` the rest; then
    ``|e_j(tau)| <= sum_p |e_pj| h^p`` and ``sigma`` stays between its least and
    largest Bernstein coefficients on ``[0, h]``. So the motion keeps within
    ``E_m = sum_j w_j sum_p |e_pj| h^p`` (plus 1e-12 of ``sum_j w_j |d_j|`` for
    rounding) of the straight piece from ``q_0 + sigma_min d`` to
    ``q_0 + sigma_max d``, and its clearance is at least that piece's swept
    clearance less ``E_m``. None when some ``E_m`` exceeds ``settle`` (a curved
    motion: the sampled bound applies). Returns the bound, a time of the
    weakest segment and the largest ``E_m``.
    """
    c = trajectory.coefficients[:, : weights.size, :]  # (M, k, n)
    h = np.diff(trajectory.breakpoints)
    n = c.shape[2]
    if n < 2 or settle <= 0.0:
        return None
    scaled = c * (h[:, None, None] ** np.arange(n))  # powers of s = tau / h on [0, 1]
    d = scaled[:, :, 1:].sum(axis=2)  # (M, k)
    dd = np.einsum("mj,mj->m", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        sigma = np.where(dd[:, None] > 0.0, np.einsum("mjp,mj->mp", scaled, d) / dd[:, None], 0.0)
    sigma[:, 0] = 0.0
    rest = scaled.copy()
    rest[:, :, 1:] -= sigma[:, None, 1:] * d[:, :, None]
    off = np.abs(rest[:, :, 1:]).sum(axis=2) @ weights + 1e-12 * (np.abs(d) @ weights)
    if float(np.max(off)) > settle:
        return None
    hull = sigma @ bernstein_matrix(n - 1).T  # Bernstein coefficients of sigma on [0, 1]
    lo, hi = hull.min(axis=1), hull.max(axis=1)
    q0 = c[:, :, 0]
    ends = np.empty((2 * len(h), weights.size))
    ends[0::2] = q0 + lo[:, None] * d
    ends[1::2] = q0 + hi[:, None] * d
    # the odd pieces join one segment's piece to the next: measured too, never used
    gaps = np.asarray(piece_clearance(ends), dtype=float)[0::2] - off
    worst = int(np.argmin(gaps))
    return float(gaps[worst]), float(trajectory.breakpoints[worst]), float(np.max(off))


def _refuted(
    required: float, tolerance: float, at: float, clearance: float
) -> tuple[CheckResult, float]:
    """The failed check of a motion that passes a configuration keeping only ``clearance``."""
    note = (
        f"{REFUTED} (sampled at t = {at:.6g} s) that keeps only {clearance:.6g} m (exact "
        "distance; an overlap counts as 0): its smallest clearance is at most that"
    )
    check = _clearance_check(required, tolerance, clearance, at, note)
    return replace(check, ok=False), clearance


def _clearance_check(
    required: float, tolerance: float, actual: float, at: float, note: str
) -> CheckResult:
    """The ``clearance`` check of a motion: ``actual`` against ``required`` within tolerance."""
    ok = math.isfinite(actual) and actual >= required - tolerance * max(1.0, required)
    return CheckResult(
        kind="clearance",
        quantity="distance",
        expected=required,
        actual=actual,
        residual=max(0.0, required - actual),
        ok=ok,
        t=at,
        note=note,
        tolerance=tolerance * max(1.0, required),
        scale=max(1.0, required),
    )
