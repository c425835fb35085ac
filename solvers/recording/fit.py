"""Fit a smooth trajectory within ``tolerance`` of every timestamped reading.

All joints share one knot vector: a cubic B-spline fitted by least squares
(``scipy.interpolate.make_lsq_spline``), C2 everywhere. It starts with interior
knots at 8 evenly spaced readings and, while some reading is farther than the
tolerance, puts a knot at the middle reading of every knot interval that
holds such a reading (knots at readings keep every interval non-empty, the
Schoenberg-Whitney condition). When an interval cannot be split any more, or
after ``MAX_ROUNDS`` rounds, the C2 interpolating cubic through every
reading is used (deviation 0 up to rounding). The result is converted to the
contract's piecewise polynomial (local time, ascending powers).

:func:`deviations` evaluates the returned coefficients at every reading time
with its own segment lookup and Horner evaluation (the certificate's side).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import BSpline, PPoly, make_interp_spline, make_lsq_spline

from solvers.errors import InvalidInput

__all__ = ["RecordingFit", "deviations", "fit_recording"]

#: Interior knots to start from (evenly spaced in reading index).
INITIAL_KNOTS = 8
#: Refinement rounds before falling back to interpolation.
MAX_ROUNDS = 40


@dataclass(frozen=True)
class RecordingFit:
    """Breakpoints (M+1,), coefficients (M, dof, 4) and how they were found."""

    breakpoints: NDArray[np.float64]
    coefficients: NDArray[np.float64]
    method: str
    rounds: int


def _check(times: NDArray[np.float64], positions: NDArray[np.float64]) -> None:
    if times.ndim != 1 or positions.ndim != 2 or positions.shape[0] != times.size:
        raise InvalidInput(
            f"positions has {positions.shape[0]} rows; times has {times.size} entries",
            loc=("positions",),
        )
    if times.size < 4:
        raise InvalidInput(f"{times.size} readings; a recording needs at least 4", loc=("times",))
    gaps = np.diff(times)
    if np.any(gaps <= 0.0):
        k = int(np.argmax(gaps <= 0.0))
        raise InvalidInput(
            f"times must increase strictly: times[{k + 1}] = {times[k + 1]:g} <= "
            f"times[{k}] = {times[k]:g}",
            loc=("times", k + 1),
        )


def _pieces(spline: BSpline) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Breakpoints and (M, dof, 4) ascending local coefficients of a vector spline."""
    dof = spline.c.shape[1]
    polys = [PPoly.from_spline(BSpline(spline.t, spline.c[:, j], spline.k)) for j in range(dof)]
    x = polys[0].x
    keep = np.diff(x) > 0.0
    coefficients = np.stack([p.c[::-1, keep].T for p in polys], axis=1)
    breakpoints = np.concatenate([x[:-1][keep], x[-1:]])
    return breakpoints, np.ascontiguousarray(coefficients)


def deviations(
    breakpoints: NDArray[np.float64],
    coefficients: NDArray[np.float64],
    times: NDArray[np.float64],
    positions: NDArray[np.float64],
) -> NDArray[np.float64]:
    """``|q(t_i) - y_i|`` per reading and joint, from the coefficients alone."""
    segment = np.clip(
        np.searchsorted(breakpoints, times, side="right") - 1, 0, len(coefficients) - 1
    )
    tau = times - breakpoints[segment]
    c = coefficients[segment]  # (N, dof, K)
    value = c[:, :, -1]
    for k in range(c.shape[2] - 2, -1, -1):
        value = value * tau[:, None] + c[:, :, k]
    return np.abs(value - positions)


def fit_recording(
    times: NDArray[np.float64], positions: NDArray[np.float64], tolerance: float
) -> RecordingFit:
    """The fit (see the module docstring); ``tolerance`` [rad or m] per joint."""
    _check(times, positions)
    n = times.size
    step = max(2, n // (INITIAL_KNOTS + 1))
    knot_index = list(range(step, n - step, step))
    for rounds in range(1, MAX_ROUNDS + 1):
        interior = times[knot_index]
        knots = np.concatenate([[times[0]] * 4, interior, [times[-1]] * 4])
        try:
            spline = make_lsq_spline(times, positions, knots, k=3)
        except (ValueError, np.linalg.LinAlgError):
            break
        breakpoints, coefficients = _pieces(spline)
        worst = deviations(breakpoints, coefficients, times, positions).max(axis=1)
        bad = worst > tolerance
        if not bad.any():
            return RecordingFit(breakpoints, coefficients, "least-squares cubic spline", rounds)
        edges = [0, *knot_index, n - 1]
        added = []
        for a, b in itertools.pairwise(edges):
            if bad[a : b + 1].any() and b - a >= 2:
                added.append((a + b) // 2)
        if not added:
            break
        knot_index = sorted(set(knot_index) | set(added))
    spline = make_interp_spline(times, positions, k=3)
    breakpoints, coefficients = _pieces(spline)
    return RecordingFit(breakpoints, coefficients, "interpolating cubic spline", MAX_ROUNDS)
