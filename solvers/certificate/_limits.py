"""Limit promises: the largest |q^(d)| over the whole motion, and the joint position bounds.

Extrema come from the compiled kernel (segment ends and stationary points by
root isolation); ``residual`` is how far ``actual`` *plus its error bound*
exceeds the limit, so ``ok`` (``residual <= tolerance``) holds for the exact
extremum whatever the rounding. A value near the edge is re-evaluated exactly.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from functools import partial
from itertools import repeat

import numpy as np
from numpy.typing import NDArray

from solvers.certificate._answer import Answer
from solvers.certificate._checks import UNIT_ROUNDOFF, CheckResult, Lines, finite_or_nan
from solvers.certificate._promises import Promises

__all__ = ["limit_checks", "position_bound_checks"]


def _discontinuity(answer: Answer, joint: int, below: int) -> CheckResult | None:
    """A failing limit check if a derivative of order < ``below`` jumps at a knot (a Dirac)."""
    if answer.t.size < 3:
        return None
    worst: tuple[float, int, int] | None = None
    for e in range(below):
        planes, summary = answer.jumps(e)
        if not summary[2, joint]:
            m = int(summary[3, joint])
            if worst is None or planes[0, m, joint] > worst[0]:
                worst = (float(planes[0, m, joint]), m, e)
    if worst is None:
        return None
    size, m, e = worst
    quantity = Promises.quantity(below)
    return CheckResult(
        "limit",
        quantity,
        math.nan,
        size,
        size,
        False,
        joint,
        float(answer.t[m + 1]),
        segment=m + 1,
        note=f"{Promises.quantity(e)} jumps by {size:.6g} at this knot, so |{quantity}| is "
        f"unbounded there (actual = the jump)",
        tolerance=0.0,
        scale=1.0,
    )


_NOTE = "max |value| over the whole motion; residual: how far actual + error exceeds the limit"


def _measured(
    quantity: str, limit: NDArray[np.float64], rows: NDArray[np.float64]
) -> list[CheckResult]:
    """One line per joint as measured (every joint limited, nothing jumps, no exact look)."""
    peaks, times, _, _, errors, tols, scales, _, over, ok = rows.tolist()
    n = len(peaks)
    return list(
        map(
            CheckResult, repeat("limit", n), repeat(quantity, n), limit.tolist(), peaks, over,
            map(bool, ok), range(n), times, repeat(None, n), repeat(_NOTE, n), tols, scales,
            errors,
        )
    )  # fmt: skip


def limit_checks(answer: Answer, d: int, limit: NDArray[np.float64]) -> Sequence[CheckResult]:
    """``max |q_j^(d)| <= limit_j`` for every joint with a finite limit."""
    rows = answer.limit_rows[d]
    measured, all_ok = answer.limit_flags[d]
    quantity = Promises.quantity(d)
    if measured:  # the common case (the survey's flag): every line as measured
        return Lines(bool(all_ok), partial(_measured, quantity, limit, rows))
    peaks, times, segments, taus, errors, tols, scales, near, _, _ = rows.tolist()
    bounds = limit.tolist()
    smooth = True
    if answer.t.size > 2 and d > 0:
        smooth = all(answer.continuous(e) for e in range(d))
    finite = [math.isfinite(b) for b in bounds]
    smooth_joint = [True] * limit.size
    if not smooth:
        planes = [answer.jumps(e)[1][2] for e in range(d)]
        smooth_joint = np.logical_and.reduce(planes).astype(bool).tolist()
    checks: list[CheckResult] = []
    for j, bound in enumerate(bounds):
        if not finite[j]:
            continue
        broken = None if smooth_joint[j] else _discontinuity(answer, j, d)
        if broken is not None:
            checks.append(replace(broken, expected=bound))
            continue
        peak, error, tol = peaks[j], errors[j], tols[j]
        if near[j]:
            segment = int(segments[j])
            exact = answer.exact_local(segment, j, d, answer.end_tau(segment, taus[j]))
            if exact is not None:
                # exact at the located point: what remains is the location's part of the
                # extremum bound, 2K / (5K + 2) <= 2/5 of it, and the final rounding
                peak = abs(float(exact))
                error = error * 2.0 / 5.0 + UNIT_ROUNDOFF * peak
        is_finite = math.isfinite(peak)
        excess = max(0.0, peak + error - bound) if is_finite else math.nan
        checks.append(
            CheckResult(
                "limit",
                quantity,
                bound,
                peak if is_finite else math.nan,
                excess,
                is_finite and excess <= tol,
                j,
                times[j],
                None,
                _NOTE,
                tol,
                scales[j],
                error,
            )
        )
    return checks


def position_bound_checks(
    answer: Answer, bounds: tuple[NDArray[np.float64], NDArray[np.float64]]
) -> list[CheckResult]:
    """``lower_j <= q_j(t) <= upper_j`` over the whole motion."""
    hi, lo, error = answer.extrema(0)
    checks = []
    for j in range(answer.c.shape[1]):
        for bound, name in ((float(bounds[0][j]), "lower"), (float(bounds[1][j]), "upper")):
            if not math.isfinite(bound):
                continue
            actual = float(lo[j] if name == "lower" else hi[j])
            err = float(error[j])
            excess = bound - (actual - err) if name == "lower" else actual + err - bound
            excess = max(0.0, excess) if math.isfinite(excess) else math.inf
            scale = max(1.0, abs(bound))
            checks.append(
                CheckResult(
                    "limit",
                    f"position_{name}",
                    bound,
                    finite_or_nan(actual),
                    finite_or_nan(excess),
                    excess <= answer.base * scale,
                    j,
                    note=f"joint {name} position limit; residual includes the error bound",
                    tolerance=answer.base * scale,
                    scale=scale,
                    error=err,
                )
            )
    return checks
