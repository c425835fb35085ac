"""Continuity promises: the jump of each derivative at every interior breakpoint.

For each joint and derivative order the check reports the knot with the largest
jump over *all* knots (each measured, the undecided or imprecise ones exactly;
``error`` is the largest error bound of any knot, so the exact largest jump is
within it); a knot that fails its own tolerance while the largest jump passes
is reported as a second, failing check.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import partial
from itertools import repeat

import numpy as np
from numpy.typing import NDArray

from solvers.certificate._answer import Answer
from solvers.certificate._checks import CheckResult, Lines
from solvers.certificate._promises import Promises
from solvers.certificate._values import join_notes

__all__ = ["continuity_checks"]

_LARGEST = "largest jump over the {} interior breakpoint(s)"
_BEYOND = "the jump furthest beyond its own tolerance"


def _line(answer: Answer, d: int, j: int, m: int, error: float, note: str) -> CheckResult:
    planes, _ = answer.jumps(d)
    gap = float(planes[0, m, j])
    gap = gap if math.isfinite(gap) else math.nan
    capped = bool(planes[5, m, j])
    scale = float(planes[4, m, j])
    return CheckResult(
        "continuity",
        Promises.quantity(d),
        0.0,
        gap,
        gap,
        bool(planes[2, m, j]),
        j,
        float(answer.t[m + 1]),
        m + 1,
        join_notes(note, answer.capped_note(d, scale) if capped else None),
        float(planes[3, m, j]),
        answer.scale_of(d) if capped else scale,
        error,
    )


def _measured(
    quantity: str, summary: NDArray[np.float64], times: list[float], note: str
) -> list[CheckResult]:
    """One line per joint as measured (every knot within its tolerance, none capped)."""
    columns = summary[:9].tolist()  # knot, error, all ok, beyond, gap, ok, tol, scale, capped
    n = len(columns[0])
    at = [int(k) + 1 for k in columns[0]]
    return list(
        map(
            CheckResult, repeat("continuity", n), repeat(quantity, n), repeat(0.0, n),
            columns[4], columns[4], map(bool, columns[5]), range(n), [times[k] for k in at],
            at, repeat(note, n), columns[6], columns[7], columns[1],
        )
    )  # fmt: skip


def continuity_checks(answer: Answer, order: int) -> Sequence[CheckResult]:
    """Derivatives 0..``order`` continuous at every interior breakpoint, per joint."""
    knots = answer.t.size - 2
    if knots <= 0:
        return []
    note = _LARGEST.format(knots)
    times = answer.t.tolist()
    parts: list[Callable[[], list[CheckResult]]] = []
    ok = True
    for d in range(order + 1):
        _, summary = answer.jumps(d)
        quantity = Promises.quantity(d)
        if d in answer.measured_jumps:  # common (the survey's flag): one line per joint, every ok
            parts.append(partial(_measured, quantity, summary, times, note))
            continue
        columns = summary[:9].tolist()  # knot, error, all ok, beyond, gap, ok, tol, scale, capped
        if all(columns[2]) and not any(columns[8]):  # after an exact look: as measured
            ok = ok and all(columns[5])
            parts.append(partial(_measured, quantity, summary, times, note))
            continue
        checks: list[CheckResult] = []
        rows = zip(*columns, strict=True)
        for j, (m, err, all_ok, beyond, gap, line_ok, tol, scale, capped) in enumerate(rows):
            m = int(m)
            if capped:
                line = _line(answer, d, j, m, err, note)
            else:
                line = CheckResult(
                    "continuity", quantity, 0.0, gap, gap, bool(line_ok), j, times[m + 1], m + 1,
                    note, tol, scale, err,
                )  # fmt: skip
            checks.append(line)
            if line_ok and not all_ok:
                k = int(beyond)
                checks.append(_line(answer, d, j, k, float(answer.jumps(d)[0][1, k, j]), _BEYOND))
        ok = ok and all(c.ok for c in checks)
        parts.append(partial(list, checks))
    return Lines(ok, lambda: [line for part in parts for line in part()])
