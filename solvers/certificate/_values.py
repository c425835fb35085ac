"""Value promises: boundary conditions and via points, each ``q_j^(d)(t) == value``.

All values of one kind are evaluated in one compiled call with their error
bounds; the few whose bound cannot decide ``ok`` (``| |residual| - tolerance |``
within it) or is not small against the tolerance are recomputed exactly.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from itertools import repeat

import numpy as np

from solvers.certificate._answer import Answer
from solvers.certificate._checks import UNIT_ROUNDOFF, CheckResult, Lines
from solvers.certificate._promises import (
    QUANTITIES,
    BoundaryCondition,
    BoundaryTable,
    Promises,
    ViaPoint,
)

__all__ = ["boundary_checks", "join_notes", "via_checks"]


def join_notes(*notes: str | None) -> str | None:
    """The non-empty notes joined by '; ' (None if there are none)."""
    text = "; ".join(n for n in notes if n)
    return text or None


def _refine(answer: Answer, row: list[float], where: tuple[int, int, int, float]) -> str | None:
    """Recompute one value check exactly in place; a note if it stays undecided."""
    segment, joint, d, time = where
    expected, tol = row[10], row[2]
    exact = answer.exact(segment, joint, d, time)
    if exact is None:
        if row[8]:
            row[7] = 0.0
            row[1] = max(row[1], float(np.nextafter(tol, math.inf)))
            return "undecided within the float error bound (exact budget spent)"
        return None
    gap = abs(exact - Fraction(expected))
    row[0], row[1] = float(exact), float(gap)
    row[4] = UNIT_ROUNDOFF * abs(row[0])
    row[7] = float(gap <= Fraction(tol))
    if not row[7] and row[1] <= tol:
        row[1] = float(np.nextafter(tol, math.inf))
    return None


def _value_lines(
    answer: Answer, kind: str, rows: slice, notes: list[str | None] | None
) -> list[CheckResult]:
    """Every line as measured (no exact look, no cap): one map over the table's columns."""
    times, joints, orders, expected = (col[rows].tolist() for col in answer.points)
    names = [QUANTITIES[d] if d < len(QUANTITIES) else Promises.quantity(d) for d in orders]
    value, residual, tol, scale, error, _, _, ok, _, _ = answer.values[:, rows].tolist()
    n = len(times)
    return list(
        map(
            CheckResult, repeat(kind, n), names, expected, value, residual, map(bool, ok),
            joints, times, repeat(None, n), repeat(None, n) if notes is None else notes,
            tol, scale, error,
        )
    )  # fmt: skip


def _value_checks(
    answer: Answer, kind: str, rows: slice, notes: list[str | None] | None
) -> Sequence[CheckResult]:
    table = answer.values[:, rows]
    refine = table[9].any()
    if not refine and not table[6].any():  # the common case: every line as measured
        ok = bool(table[7].all())
        return Lines(ok, lambda: _value_lines(answer, kind, rows, notes))
    times, joints, orders, expected = (col[rows].tolist() for col in answer.points)
    names = [QUANTITIES[d] if d < len(QUANTITIES) else Promises.quantity(d) for d in orders]
    checks = []
    for i, row in enumerate(zip(*table.tolist(), strict=True)):
        value, residual, tol, scale, error, segment, capped, ok, _, again = row
        note = notes[i] if notes is not None else None
        d = orders[i]
        if again and refine:
            line = [*row, expected[i]]
            extra = _refine(answer, line, (int(segment), joints[i], d, times[i]))
            value, residual, error, ok = line[0], line[1], line[4], line[7]
            note = join_notes(note, extra)
        if capped:
            note = join_notes(note, answer.capped_note(d, scale))
            scale = answer.scale_of(d)
        checks.append(
            CheckResult(
                kind,
                names[i],
                expected[i],
                value if math.isfinite(value) else math.nan,
                residual if math.isfinite(residual) else math.nan,
                bool(ok),
                joints[i],
                times[i],
                None,
                note,
                tol,
                scale,
                error,
            )
        )
    return checks


def boundary_checks(answer: Answer, boundary: Sequence[BoundaryCondition]) -> Sequence[CheckResult]:
    """Every condition the request set at a time: ``q_j^(d)(t) == value``."""
    if not boundary:
        return []
    notes = boundary.notes if isinstance(boundary, BoundaryTable) else [bc.note for bc in boundary]
    return _value_checks(answer, "boundary", slice(0, len(boundary)), notes)


def via_checks(answer: Answer, vias: list[ViaPoint]) -> Sequence[CheckResult]:
    """Every waypoint the motion must pass: ``q_j(t) == value``."""
    if not vias:
        return []
    start = answer.boundary_count
    return _value_checks(answer, "via", slice(start, start + len(vias)), None)
