"""The one output shape of motion: a piecewise polynomial in time per coordinate.

Segment ``m``, coordinate ``j`` is ``q_j(t) = sum_k c[m, j, k] (t - t_m)^k`` for
``t_m <= t <= t_(m+1)`` (local time, ascending powers).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["PiecewisePolynomial", "derivative_coefficients", "taylor_shift"]

FloatArray = NDArray[np.float64]


def derivative_coefficients(coefficients: FloatArray, order: int) -> FloatArray:
    """Coefficients of the ``order``-th derivative (last axis; same length, zero-padded)."""
    c = np.asarray(coefficients, dtype=float)
    if order == 0:
        return c.copy()
    k = c.shape[-1]
    out = np.zeros_like(c)
    for power in range(order, k):
        factor = math.perm(power, order)
        out[..., power - order] = c[..., power] * factor
    return out


def taylor_shift(coefficients: FloatArray, shift: float) -> FloatArray:
    """Re-expand ``sum c_k tau^k`` around ``tau = shift``: coefficients of ``p(shift + s)`` in s."""
    c = np.asarray(coefficients, dtype=float)
    k = c.shape[-1]
    out = np.zeros_like(c)
    for n in range(k):
        # d^n p / d tau^n (shift) / n!
        acc = np.zeros(c.shape[:-1])
        for power in range(k - 1, n - 1, -1):
            acc = acc * shift + c[..., power] * math.comb(power, n)
        out[..., n] = acc
    return out


def _roots_in(coefficients: FloatArray, h: float) -> list[float]:
    """Real roots in (0, h) of ``sum c_k tau^k``.

    Found in the scaled variable s = tau / h, where terms below 1e-15 of the
    largest are dropped (a 1e-77 leading coefficient would otherwise give a
    companion matrix full of overflow); the dropped terms move a root of the
    derivative, hence the extremum value, only to second order.
    """
    scaled = coefficients * h ** np.arange(coefficients.size)
    big = float(np.max(np.abs(scaled))) if scaled.size else 0.0
    if big == 0.0:
        return []
    keep = np.flatnonzero(np.abs(scaled) > 1e-15 * big)
    scaled = scaled[: keep[-1] + 1]
    if scaled.size < 2:
        return []
    roots = np.roots(scaled[::-1])
    real = roots[np.abs(roots.imag) <= 1e-9 * (1.0 + np.abs(roots.real))].real
    return [float(r) * h for r in real if 0.0 < r < 1.0]


@dataclass(frozen=True, eq=False)
class PiecewisePolynomial:
    """Piecewise polynomial trajectory of ``dof`` coordinates over ``M`` segments.

    ``breakpoints``: (M+1,) strictly increasing absolute times [s].
    ``coefficients``: (M, dof, K) local-time coefficients, ascending powers.
    """

    breakpoints: FloatArray
    coefficients: FloatArray

    def __post_init__(self) -> None:
        b = np.ascontiguousarray(self.breakpoints, dtype=float)
        c = np.ascontiguousarray(self.coefficients, dtype=float)
        if b.ndim != 1 or b.size < 2:
            raise ValueError(f"breakpoints must be 1-D with at least 2 entries, got {b.shape}")
        if c.ndim != 3 or c.shape[0] != b.size - 1 or c.shape[2] < 1:
            raise ValueError(
                f"coefficients must be (M, dof, K) with M = {b.size - 1}, got {c.shape}"
            )
        if not np.all(np.isfinite(b)) or not np.all(np.isfinite(c)):
            raise ValueError("breakpoints and coefficients must be finite")
        if np.any(np.diff(b) <= 0):
            raise ValueError("breakpoints must be strictly increasing")
        object.__setattr__(self, "breakpoints", b)
        object.__setattr__(self, "coefficients", c)

    @property
    def segments(self) -> int:
        """Number of segments M."""
        return int(self.coefficients.shape[0])

    @property
    def dof(self) -> int:
        """Number of coordinates."""
        return int(self.coefficients.shape[1])

    @property
    def order(self) -> int:
        """Coefficients per polynomial (degree + 1)."""
        return int(self.coefficients.shape[2])

    @property
    def start_time(self) -> float:
        """t_0 [s]."""
        return float(self.breakpoints[0])

    @property
    def end_time(self) -> float:
        """t_M [s]."""
        return float(self.breakpoints[-1])

    @property
    def duration(self) -> float:
        """t_M - t_0 [s]."""
        return self.end_time - self.start_time

    def segment_of(self, times: ArrayLike) -> NDArray[np.intp]:
        """Index of the segment that holds each time (clamped to the first/last)."""
        t = np.asarray(times, dtype=float)
        idx = np.searchsorted(self.breakpoints, t, side="right") - 1
        return np.clip(idx, 0, self.segments - 1)

    def evaluate(self, times: ArrayLike, derivative: int = 0) -> FloatArray:
        """Values of the ``derivative``-th derivative at ``times``: shape (len(times), dof)."""
        t = np.atleast_1d(np.asarray(times, dtype=float))
        idx = self.segment_of(t)
        tau = t - self.breakpoints[idx]
        c = derivative_coefficients(self.coefficients, derivative)[idx]  # (n, dof, K)
        out = np.zeros((t.size, self.dof))
        for power in range(self.order - 1 - derivative, -1, -1):
            out = out * tau[:, None] + c[:, :, power]
        return out

    def derivative(self, order: int = 1) -> PiecewisePolynomial:
        """The ``order``-th derivative as a piecewise polynomial (same coefficient length)."""
        return PiecewisePolynomial(
            self.breakpoints, derivative_coefficients(self.coefficients, order)
        )

    def max_abs(self, derivative: int) -> tuple[FloatArray, FloatArray]:
        """Exact largest |d^n q_j / dt^n| over the whole trajectory, per coordinate.

        Candidates are the segment ends and the real roots inside each segment
        of the next derivative. Returns (values, times), each of shape (dof,).
        """
        values = np.zeros(self.dof)
        times = np.full(self.dof, self.start_time)
        d = derivative_coefficients(self.coefficients, derivative)
        dd = derivative_coefficients(self.coefficients, derivative + 1)
        h = np.diff(self.breakpoints)
        for m in range(self.segments):
            for j in range(self.dof):
                cand = [0.0, float(h[m])]
                cand.extend(_roots_in(dd[m, j], float(h[m])))
                taus = np.asarray(cand)
                vals = np.abs(np.polynomial.polynomial.polyval(taus, d[m, j]))
                k = int(np.argmax(vals))
                if vals[k] > values[j]:
                    values[j] = float(vals[k])
                    times[j] = float(self.breakpoints[m] + taus[k])
        return values, times

    def shifted(self, offset: float) -> PiecewisePolynomial:
        """The same motion with every breakpoint moved by ``offset`` [s]."""
        return PiecewisePolynomial(self.breakpoints + offset, self.coefficients)

    def with_order(self, order: int) -> PiecewisePolynomial:
        """Pad the coefficient lists with zeros up to ``order`` entries."""
        if order < self.order:
            raise ValueError(f"cannot shrink order {self.order} to {order}")
        pad = np.zeros((self.segments, self.dof, order - self.order))
        return PiecewisePolynomial(
            self.breakpoints, np.concatenate([self.coefficients, pad], axis=2)
        )

    @staticmethod
    def concatenate(pieces: Sequence[PiecewisePolynomial]) -> PiecewisePolynomial:
        """Join pieces end to start (each piece must start where the previous ended)."""
        if not pieces:
            raise ValueError("nothing to concatenate")
        order = max(p.order for p in pieces)
        pieces = [p.with_order(order) for p in pieces]
        for a, b in itertools.pairwise(pieces):
            if abs(a.end_time - b.start_time) > 1e-12 * max(1.0, abs(a.end_time)):
                raise ValueError("pieces are not contiguous in time")
        breaks = np.concatenate([pieces[0].breakpoints] + [p.breakpoints[1:] for p in pieces[1:]])
        coeffs = np.concatenate([p.coefficients for p in pieces], axis=0)
        return PiecewisePolynomial(breaks, coeffs)

    @staticmethod
    def stack_coordinates(
        per_coordinate: Sequence[tuple[FloatArray, FloatArray]], merge_tolerance: float = 1e-12
    ) -> PiecewisePolynomial:
        """Merge one-coordinate pieces with different breakpoints onto common breakpoints.

        ``per_coordinate[j] = (breakpoints_j, coefficients_j (M_j, K_j))``; all must
        span the same interval. Breakpoints closer than ``merge_tolerance`` [s] are
        merged; each polynomial is re-expanded (Taylor shift) at the new knots.
        """
        starts = {float(b[0]) for b, _ in per_coordinate}
        ends = [float(b[-1]) for b, _ in per_coordinate]
        if max(ends) - min(ends) > 1e-9 * max(1.0, abs(max(ends))) or len(starts) != 1:
            raise ValueError("coordinates must span the same time interval")
        allb = np.sort(np.concatenate([np.asarray(b, dtype=float) for b, _ in per_coordinate]))
        merged = [float(allb[0])]
        for t in allb[1:]:
            if t - merged[-1] > merge_tolerance:
                merged.append(float(t))
        merged[-1] = max(ends)
        knots = np.asarray(merged)
        order = max(np.asarray(c).shape[1] for _, c in per_coordinate)
        out = np.zeros((knots.size - 1, len(per_coordinate), order))
        for j, (b, c) in enumerate(per_coordinate):
            b = np.asarray(b, dtype=float)
            c = np.asarray(c, dtype=float)
            mids = 0.5 * (knots[:-1] + knots[1:])
            seg = np.clip(np.searchsorted(b, mids, side="right") - 1, 0, c.shape[0] - 1)
            for m, s in enumerate(seg):
                shifted = taylor_shift(c[s], knots[m] - b[s])
                out[m, j, : shifted.size] = shifted
        return PiecewisePolynomial(knots, out)
