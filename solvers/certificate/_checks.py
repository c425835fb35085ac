"""The certificate: every promise recomputed from the returned coefficients alone.

This module deliberately does its own polynomial arithmetic (falling-factorial
derivatives, Horner evaluation, real roots from companion-matrix eigenvalues)
and its own segment lookup, sharing nothing with the solvers' evaluation code.
Limits are checked exactly: the extrema of ``|q^(d)|`` on each segment are at
the segment ends or at the real roots of ``q^(d+1)``. Every array step covers
all joints and segments at once, so a certificate costs a few numpy calls per
derivative order, not per check.

Tolerances: a value matches when ``|actual - expected| <= tol * max(1, |expected|, S)``,
where ``S = sum_k |c_k tau^k|`` is the size of the polynomial's terms at that
point (the scale below which double precision cannot resolve the value: an
acceleration of a segment whose terms are 1e6 is only known to ~1e-10, however
exact its coefficients); a continuity jump likewise against the larger of the
two sides and the left side's terms; a limit holds when
``max |q^(d)| <= limit + tol * max(1, limit)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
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


def _falling(power: NDArray[np.int64], order: int) -> NDArray[np.float64]:
    """Power (power - 1) ... (power - order + 1), zero where power < order."""
    out = np.ones(power.shape)
    for i in range(order):
        out = out * (power - i)
    return np.where(power >= order, out, 0.0)


def _stationary_batch(scaled: NDArray[np.float64]) -> NDArray[np.float64]:
    """Real roots in (0, 1) of the derivatives of the rows of ``scaled`` (NaN-padded).

    Row ``p`` is ``sum_k scaled[p, k] u^k`` on ``u`` in [0, 1]. Each derivative
    is cut to its effective degree (terms below 1e-15 of its largest are
    dropped, so a 1e-77 leading coefficient cannot blow up the companion
    matrix; that moves a stationary point, hence the extreme value, only to
    second order); rows of equal degree share one batched eigenvalue solve.
    """
    rows, k = scaled.shape
    out = np.full((rows, max(k - 2, 1)), np.nan)
    if k < 3:
        return out
    slope = scaled[:, 1:] * np.arange(1, k)
    peak = np.max(np.abs(slope), axis=1, keepdims=True)
    significant = np.abs(slope) > 1e-15 * np.where(peak > 0, peak, 1.0)
    last = k - 2 - np.argmax(significant[:, ::-1], axis=1)
    degree = np.where(significant.any(axis=1), last, 0)
    for deg in range(1, k - 1):
        group = np.flatnonzero(degree == deg)
        if group.size == 0:
            continue
        monic = slope[group, :deg] / slope[group, deg][:, None]
        companion = np.zeros((group.size, deg, deg))
        if deg > 1:
            companion[:, 1:, :-1] = np.eye(deg - 1)
        companion[:, :, -1] = -monic
        roots = np.linalg.eigvals(companion)
        real = np.abs(roots.imag) <= 1e-7 * (1.0 + np.abs(roots.real))
        inside = real & (roots.real > 0.0) & (roots.real < 1.0)
        out[group, :deg] = np.where(inside, roots.real, np.nan)
    return out


class _Segments:
    """The returned coefficients, read independently of the solver's types (vectorized).

    Derivative coefficients, knot jumps and extreme candidates are computed
    once per derivative order for every joint together and then reused.
    """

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
        self._powers = np.arange(self.c.shape[2])
        self._derivs: dict[int, NDArray[np.float64]] = {}
        self._jumps: dict[int, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
        self._candidates: dict[tuple[int, bool], tuple[NDArray[np.float64], ...]] = {}

    def deriv(self, order: int) -> NDArray[np.float64]:
        """Local-time coefficients of the ``order``-th derivative, (M, dof, K), shifted down."""
        out = self._derivs.get(order)
        if out is None:
            k = self.c.shape[2]
            out = np.zeros_like(self.c)
            if order < k:
                out[:, :, : k - order] = self.c[:, :, order:] * _falling(
                    self._powers[order:], order
                )
            self._derivs[order] = out
        return out

    def values_at(
        self,
        times: NDArray[np.float64],
        joints: NDArray[np.int64],
        orders: NDArray[np.int64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``q_joint^(order)(time)`` for each entry (end time -> last segment), Horner's rule.

        Also returns each value's rounding scale ``sum_k |c_k tau^k|``: no
        evaluation in double precision resolves the value better than about
        ``1e-16`` of it.
        """
        m = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, self.h.size - 1)
        tau = times - self.t[m]
        out = np.empty(times.size)
        magnitude = np.empty(times.size)
        for d in np.unique(orders):
            sel = orders == d
            poly = self.deriv(int(d))[m[sel], joints[sel], :]
            acc = np.zeros(poly.shape[0])
            size = np.zeros(poly.shape[0])
            for power in range(poly.shape[1] - 1, -1, -1):
                acc = acc * tau[sel] + poly[:, power]
                size = size * np.abs(tau[sel]) + np.abs(poly[:, power])
            out[sel] = acc
            magnitude[sel] = size
        return out, magnitude

    def jumps(self, order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """|left - right| of the ``order``-th derivative at the interior knots, and its scale.

        Both are (M-1, dof); the scale is ``max(1, |left|, |right|, sum |left terms|)``
        (the last: the rounding scale of evaluating the left piece at its end).
        """
        cached = self._jumps.get(order)
        if cached is None:
            d = self.deriv(order)
            terms = d[:-1] * self.h[:-1, None, None] ** self._powers
            left = np.sum(terms, axis=2)
            right = d[1:, :, 0]
            scale = np.maximum(1.0, np.maximum(np.abs(left), np.abs(right)))
            scale = np.maximum(scale, np.sum(np.abs(terms), axis=2))
            cached = (np.abs(left - right), scale)
            self._jumps[order] = cached
        return cached

    def worst_jump(self, joint: int, up_to: int) -> tuple[float, float, int] | None:
        """Largest jump of any derivative 0..``up_to`` at an interior knot, if one is not tiny.

        Returns (jump, knot time, derivative order) or None when every such
        derivative is continuous to the tolerance.
        """
        worst: tuple[float, float, int] | None = None
        if self.h.size < 2:
            return None
        for d in range(up_to + 1):
            gap, scale = self.jumps(d)
            bad = gap[:, joint] > self.jump_tolerance * scale[:, joint]
            if bad.any():
                m = int(np.argmax(np.where(bad, gap[:, joint], -1.0)))
                if worst is None or gap[m, joint] > worst[0]:
                    worst = (float(gap[m, joint]), float(self.t[m + 1]), d)
        return worst

    def candidate_values(
        self, derivative: int, signed: bool = False
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Values (or |values|) of q^(derivative) at every segment's ends and stationary points.

        Returns ``(values, u)``, both (dof, M, C): NaN where a segment has fewer
        candidates; ``u = tau / h`` in [0, 1] is each candidate's position. One
        batched root solve covers every joint and segment.
        """
        key = (derivative, signed)
        cached = self._candidates.get(key)
        if cached is None:
            poly = self.deriv(derivative).transpose(1, 0, 2)  # (dof, M, K)
            dof, segments, k = poly.shape
            scaled = (poly * self.h[None, :, None] ** self._powers).reshape(dof * segments, k)
            inner = _stationary_batch(scaled)
            u = np.empty((dof * segments, 2 + inner.shape[1]))
            u[:, 0], u[:, 1], u[:, 2:] = 0.0, 1.0, inner
            safe = np.nan_to_num(u, nan=0.0)
            values = np.zeros_like(u)
            for power in range(k - 1, -1, -1):
                values = values * safe + scaled[:, power : power + 1]
            if not signed:
                values = np.abs(values)
            values = np.where(np.isnan(u), np.nan, values)
            shape = (dof, segments, u.shape[1])
            cached = (values.reshape(shape), u.reshape(shape))
            self._candidates[key] = cached
        return cached[0], cached[1]

    def extremes(self, derivative: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Largest |q^(derivative)| of every joint and its time (dof,), from derivative roots.

        A joint whose segment-end values are not all finite gets ``inf`` at the start time.
        """
        values, u = self.candidate_values(derivative)
        dof, segments, count = values.shape
        flat = np.where(np.isnan(values), -np.inf, values).reshape(dof, segments * count)
        best = np.argmax(flat, axis=1)
        m, i = np.divmod(best, count)
        rows = np.arange(dof)
        peaks = flat[rows, best]
        times = self.t[m] + u[rows, m, i] * self.h[m]
        broken = ~np.isfinite(values[:, :, :2]).all(axis=(1, 2))
        peaks = np.where(broken, np.inf, peaks)
        times = np.where(broken, self.t[0], times)
        return peaks, times


def _match(expected: float, actual: float, tol: float, size: float = 0.0) -> tuple[float, bool]:
    """``|actual - expected| <= tol max(1, |expected|, size)``; ``size``: the rounding scale."""
    residual = abs(actual - expected)
    ok = math.isfinite(actual) and residual <= tol * max(1.0, abs(expected), size)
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

    if promises.boundary:
        times = np.array([bc.time for bc in promises.boundary], dtype=float)
        joints = np.array([bc.joint for bc in promises.boundary], dtype=np.int64)
        orders = np.array([bc.derivative for bc in promises.boundary], dtype=np.int64)
        measured, sizes = seg.values_at(times, joints, orders)
        for bc, actual, size in zip(
            promises.boundary, measured.tolist(), sizes.tolist(), strict=True
        ):
            residual, ok = _match(bc.value, actual, tolerance, size)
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
    if promises.vias:
        times = np.array([via.time for via in promises.vias], dtype=float)
        joints = np.array([via.joint for via in promises.vias], dtype=np.int64)
        measured, sizes = seg.values_at(times, joints, np.zeros(times.size, dtype=np.int64))
        for via, actual, size in zip(promises.vias, measured.tolist(), sizes.tolist(), strict=True):
            residual, ok = _match(via.value, actual, tolerance, size)
            checks.append(
                CheckResult(
                    "via",
                    "position",
                    via.value,
                    _finite(actual),
                    residual,
                    ok,
                    via.joint,
                    via.time,
                )
            )
    dof = seg.c.shape[1]
    knots = seg.h.size - 1
    for d in range(promises.continuity_order + 1 if knots else 0):
        gap, scale = seg.jumps(d)
        ratio = gap / scale
        for j in range(dof):
            m = int(np.argmax(ratio[:, j]))
            jump = float(gap[m, j])
            ok = bool(np.all(np.isfinite(gap[:, j]))) and float(ratio[m, j]) <= tolerance
            checks.append(
                CheckResult(
                    "continuity",
                    Promises.quantity(d),
                    0.0,
                    _finite(jump),
                    _finite(jump),
                    ok,
                    j,
                    float(seg.t[m + 1]),
                    segment=m + 1,
                    note=f"largest jump over the {knots} interior breakpoint(s)",
                )
            )
    for d, limit in sorted(promises.limits.items()):
        peaks, times = seg.extremes(d) if np.isfinite(limit).any() else (limit, limit)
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
            peak, when = float(peaks[j]), float(times[j])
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
    values, _ = seg.candidate_values(0, signed=True)
    return float(np.nanmin(values[joint])), float(np.nanmax(values[joint]))
