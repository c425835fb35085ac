"""The certificate: every promise recomputed from the returned coefficients alone.

This module deliberately does its own polynomial arithmetic with
``numpy.polynomial.polynomial`` (``polyval``, ``polyder``, ``polyroots``) and
its own segment lookup, sharing nothing with the solvers' evaluation code.
Limits are checked exactly: the extrema of ``|q^(d)|`` on each segment are at
the segment ends or at the real roots of ``q^(d+1)``.

Tolerances: a value matches when ``|actual - expected| <= tol * max(1, |expected|)``;
a limit holds when ``max |q^(d)| <= limit + tol * max(1, limit)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly
from numpy.typing import NDArray

from solvers.certificate._promises import Promises

__all__ = ["DEFAULT_TOLERANCE", "Certificate", "CheckResult", "certify", "combine"]

DEFAULT_TOLERANCE = 1e-9


@dataclass(frozen=True)
class CheckResult:
    """One certificate line (the wire's ``Check``)."""

    kind: str
    quantity: str
    expected: float
    actual: float
    residual: float
    ok: bool
    joint: int | None = None
    t: float | None = None
    segment: int | None = None
    note: str | None = None


@dataclass(frozen=True)
class Certificate:
    """All checks of one answer; ``ok`` only if every check is ok."""

    ok: bool
    tolerance: float
    checks: tuple[CheckResult, ...]

    def failures(self) -> list[CheckResult]:
        """The checks that failed."""
        return [c for c in self.checks if not c.ok]


def combine(tolerance: float, *groups: Sequence[CheckResult]) -> Certificate:
    """Build a certificate from groups of checks."""
    checks = tuple(c for group in groups for c in group)
    return Certificate(ok=all(c.ok for c in checks), tolerance=tolerance, checks=checks)


def _finite(x: float) -> float:
    return x if math.isfinite(x) else float("nan")


class _Segments:
    """The returned coefficients, read independently of the solver's types."""

    def __init__(
        self,
        breakpoints: NDArray[np.float64],
        coefficients: NDArray[np.float64],
        jump_tolerance: float = DEFAULT_TOLERANCE,
    ) -> None:
        self.t = np.asarray(breakpoints, dtype=float)
        self.c = np.asarray(coefficients, dtype=float)
        self.h = np.diff(self.t)
        self.jump_tolerance = jump_tolerance

    def locate(self, time: float) -> tuple[int, float]:
        """Segment and local time of an absolute time (end time -> last segment)."""
        m = int(np.searchsorted(self.t, time, side="right")) - 1
        m = min(max(m, 0), self.h.size - 1)
        return m, time - float(self.t[m])

    def value(self, segment: int, joint: int, tau: float, derivative: int) -> float:
        poly = self.c[segment, joint]
        if derivative:
            poly = npoly.polyder(poly, derivative)
        return float(npoly.polyval(tau, poly))

    def at(self, time: float, joint: int, derivative: int) -> float:
        m, tau = self.locate(time)
        return self.value(m, joint, tau, derivative)

    def worst_jump(self, joint: int, up_to: int) -> tuple[float, float, int] | None:
        """Largest jump of any derivative 0..``up_to`` at an interior knot, if one is not tiny.

        Returns (jump, knot time, derivative order) or None when every such
        derivative is continuous to the tolerance.
        """
        worst: tuple[float, float, int] | None = None
        for m in range(1, self.h.size):
            for d in range(up_to + 1):
                left = self.value(m - 1, joint, float(self.h[m - 1]), d)
                right = self.value(m, joint, 0.0, d)
                gap = abs(left - right)
                if gap > self.jump_tolerance * max(1.0, abs(left), abs(right)) and (
                    worst is None or gap > worst[0]
                ):
                    worst = (gap, float(self.t[m]), d)
        return worst

    def extreme(self, joint: int, derivative: int) -> tuple[float, float]:
        """Largest |q^(derivative)| of ``joint`` and its time, from derivative roots."""
        best, best_t = 0.0, float(self.t[0])
        for m in range(self.h.size):
            poly = npoly.polyder(self.c[m, joint], derivative) if derivative else self.c[m, joint]
            cand = [0.0, float(self.h[m]), *_stationary(poly, float(self.h[m]))]
            for tau in cand:
                v = abs(float(npoly.polyval(tau, poly)))
                if not math.isfinite(v):
                    return float("inf"), float(self.t[m] + tau)
                if v > best:
                    best, best_t = v, float(self.t[m] + tau)
        return best, best_t


def _stationary(poly: NDArray[np.float64], h: float) -> list[float]:
    """Local times in (0, h) where ``d poly / d tau`` vanishes.

    The slope is mapped to u = tau / h in [0, 1] first; negligible high-order
    terms (below 1e-15 of the largest scaled term) are dropped before
    ``polyroots`` so that a 1e-77 coefficient cannot blow up the companion
    matrix; that moves the stationary points, and so the extreme values, only
    to second order.
    """
    if poly.size < 2:
        return []
    slope = npoly.polyder(poly) * h ** np.arange(poly.size - 1)
    peak = float(np.max(np.abs(slope)))
    if peak == 0.0:
        return []
    significant = np.flatnonzero(np.abs(slope) > 1e-15 * peak)
    slope = slope[: significant[-1] + 1]
    if slope.size < 2:
        return []
    return [
        float(u.real) * h
        for u in npoly.polyroots(slope)
        if abs(u.imag) <= 1e-7 * (1.0 + abs(u.real)) and 0.0 < u.real < 1.0
    ]


def _match(expected: float, actual: float, tol: float) -> tuple[float, bool]:
    residual = abs(actual - expected)
    ok = math.isfinite(actual) and residual <= tol * max(1.0, abs(expected))
    return _finite(residual), ok


def certify(
    breakpoints: NDArray[np.float64],
    coefficients: NDArray[np.float64],
    promises: Promises,
    tolerance: float = DEFAULT_TOLERANCE,
) -> Certificate:
    """Check every promise on the returned ``breakpoints`` and ``coefficients``."""
    seg = _Segments(breakpoints, coefficients, tolerance)
    checks: list[CheckResult] = []
    finite = bool(np.all(np.isfinite(seg.c)) and np.all(np.isfinite(seg.t)))
    increasing = bool(np.all(seg.h > 0))
    checks.append(
        CheckResult(
            "feasibility",
            "finite_and_increasing",
            1.0,
            float(finite and increasing),
            0.0 if finite and increasing else 1.0,
            finite and increasing,
            note="every coefficient finite, breakpoints strictly increasing",
        )
    )
    if not (finite and increasing):
        return combine(tolerance, checks)

    for bc in promises.boundary:
        actual = seg.at(bc.time, bc.joint, bc.derivative)
        residual, ok = _match(bc.value, actual, tolerance)
        checks.append(
            CheckResult(
                "boundary",
                Promises.quantity(bc.derivative),
                bc.value,
                _finite(actual),
                residual,
                ok,
                bc.joint,
                bc.time,
                note=bc.note,
            )
        )
    for via in promises.vias:
        actual = seg.at(via.time, via.joint, 0)
        residual, ok = _match(via.value, actual, tolerance)
        checks.append(
            CheckResult(
                "via", "position", via.value, _finite(actual), residual, ok, via.joint, via.time
            )
        )
    dof = seg.c.shape[1]
    for m in range(1, seg.h.size):
        for d in range(promises.continuity_order + 1):
            for j in range(dof):
                left = seg.value(m - 1, j, float(seg.h[m - 1]), d)
                right = seg.value(m, j, 0.0, d)
                jump = abs(left - right)
                ok = math.isfinite(jump) and jump <= tolerance * max(1.0, abs(left), abs(right))
                checks.append(
                    CheckResult(
                        "continuity",
                        Promises.quantity(d),
                        0.0,
                        _finite(jump),
                        _finite(jump),
                        ok,
                        j,
                        float(seg.t[m]),
                        segment=m,
                    )
                )
    for d, limit in sorted(promises.limits.items()):
        for j in range(dof):
            bound = float(limit[j])
            if not math.isfinite(bound):
                continue
            discontinuity = seg.worst_jump(j, d - 1)
            if discontinuity is not None:
                # A lower derivative jumps at a knot: |q^(d)| is unbounded there (a Dirac).
                size, knot_time, order = discontinuity
                checks.append(
                    CheckResult(
                        "limit",
                        Promises.quantity(d),
                        bound,
                        size,
                        size,
                        False,
                        j,
                        knot_time,
                        note=f"{Promises.quantity(order)} jumps by {size:.6g} at this knot, so "
                        f"|{Promises.quantity(d)}| is unbounded there (actual = the jump)",
                    )
                )
                continue
            peak, when = seg.extreme(j, d)
            excess = max(0.0, peak - bound)
            ok = math.isfinite(peak) and peak <= bound + tolerance * max(1.0, bound)
            checks.append(
                CheckResult(
                    "limit",
                    Promises.quantity(d),
                    bound,
                    _finite(peak),
                    _finite(excess),
                    ok,
                    j,
                    when,
                    note="max |value| over the whole trajectory (exact)",
                )
            )
    if promises.position_bounds is not None:
        lower, upper = promises.position_bounds
        for j in range(dof):
            lo, hi = _position_range(seg, j)
            for bound, actual, name in (
                (float(lower[j]), lo, "lower"),
                (float(upper[j]), hi, "upper"),
            ):
                if not math.isfinite(bound):
                    continue
                excess = max(0.0, bound - actual) if name == "lower" else max(0.0, actual - bound)
                ok = excess <= tolerance * max(1.0, abs(bound))
                checks.append(
                    CheckResult(
                        "limit",
                        f"position_{name}",
                        bound,
                        actual,
                        excess,
                        ok,
                        j,
                        note=f"joint {name} position limit (exact)",
                    )
                )
    for f in promises.feasibility:
        if f.relation == ">=":
            residual = max(0.0, f.required - f.actual)
            ok = f.actual >= f.required - tolerance * max(1.0, abs(f.required))
        elif f.relation == "<=":
            residual = max(0.0, f.actual - f.required)
            ok = f.actual <= f.required + tolerance * max(1.0, abs(f.required))
        else:
            residual, ok = _match(f.required, f.actual, tolerance)
        checks.append(
            CheckResult(
                "feasibility",
                f.quantity,
                f.required,
                f.actual,
                residual,
                ok,
                f.joint,
                segment=f.segment,
                note=f.note,
            )
        )
    return combine(tolerance, checks)


def _position_range(seg: _Segments, joint: int) -> tuple[float, float]:
    lo, hi = math.inf, -math.inf
    for m in range(seg.h.size):
        poly = seg.c[m, joint]
        cand = [0.0, float(seg.h[m]), *_stationary(poly, float(seg.h[m]))]
        vals = npoly.polyval(np.asarray(cand), poly)
        lo, hi = min(lo, float(np.min(vals))), max(hi, float(np.max(vals)))
    return lo, hi
