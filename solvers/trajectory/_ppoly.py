"""The one output shape of motion: a piecewise polynomial in time per coordinate.

Segment ``m``, coordinate ``j`` is ``q_j(t) = sum_k c[m, j, k] (t - t_m)^k`` for
``t_m <= t <= t_(m+1)`` (local time, ascending powers).
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeGuard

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


def taylor_shift(coefficients: FloatArray, shift: float | FloatArray) -> FloatArray:
    """Re-expand ``sum c_k tau^k`` around ``tau = shift``: coefficients of ``p(shift + s)`` in s.

    ``shift`` may be an array broadcasting against ``coefficients.shape[:-1]``.
    """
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


@functools.lru_cache(maxsize=64)
def _derivative_rows(k: int, orders: tuple[int, ...]) -> FloatArray:
    """Rows (K * len(orders), K) that map coefficients to every derivative's coefficients.

    Row ``p * len(orders) + i`` gives the ``tau^p`` coefficient of the
    ``orders[i]``-th derivative (``(p + d)! / p!`` at column ``p + d``).
    """
    table = np.zeros((k, len(orders), k))
    for i, d in enumerate(orders):
        for power in range(d, k):
            table[power - d, i, power] = math.perm(power, d)
    rows = table.reshape(k * len(orders), k)
    rows.flags.writeable = False
    return rows


def _is_vector(times: ArrayLike) -> TypeGuard[FloatArray]:
    """Whether ``times`` is already a 1-D float array (no conversion needed)."""
    return isinstance(times, np.ndarray) and times.ndim == 1 and times.dtype == np.float64


def _batched_roots_in(coefficients: FloatArray, h: FloatArray) -> FloatArray:
    """Real roots in (0, h_p) of each row ``sum_k c[p, k] tau^k``; NaN-padded, (P, K-1).

    Each row is rescaled to s = tau / h_p and cut to its effective degree
    (terms below 1e-15 of the largest dropped: a 1e-77 leading coefficient
    would otherwise fill the companion matrix with overflow; that moves a root
    of the derivative, hence an extremum, only to second order). Rows of one
    degree share one batched eigenvalue solve of their companion matrices.
    """
    rows, k = coefficients.shape
    out = np.full((rows, max(k - 1, 1)), np.nan)
    if k < 2:
        return out
    scaled = coefficients * h[:, None] ** np.arange(k)[None, :]
    big = np.max(np.abs(scaled), axis=1)
    keep = np.abs(scaled) > 1e-15 * np.where(big > 0, big, np.inf)[:, None]
    degree = np.where(keep.any(axis=1), k - 1 - np.argmax(keep[:, ::-1], axis=1), 0)
    for deg in np.unique(degree):
        if deg < 1:
            continue
        rows_of = np.flatnonzero(degree == deg)
        lead = scaled[rows_of, deg]
        companion = np.zeros((rows_of.size, deg, deg))
        companion[:, 0, :] = -scaled[rows_of, deg - 1 :: -1][:, :deg] / lead[:, None]
        if deg > 1:
            companion[:, 1:, :-1] = np.eye(deg - 1)
        eig = np.linalg.eigvals(companion)
        ok = (np.abs(eig.imag) <= 1e-9 * (1.0 + np.abs(eig.real))) & (eig.real > 0) & (eig.real < 1)
        out[rows_of, :deg] = np.where(ok, eig.real * h[rows_of, None], np.nan)
    return out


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
        # a finite sum has finite terms (NaN and inf propagate); only an overflowing
        # sum of finite terms needs the elementwise look
        total = float(np.add.reduce(b) + np.add.reduce(c, axis=None))
        finite = math.isfinite(total) or (np.isfinite(b).all() and np.isfinite(c).all())
        if not finite:
            raise ValueError("breakpoints and coefficients must be finite")
        if not (b[1] > b[0] if b.size == 2 else bool((b[1:] > b[:-1]).all())):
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
        return self.evaluate_orders(times, (derivative,))[0]

    def evaluate_orders(self, times: ArrayLike, orders: Sequence[int]) -> list[FloatArray]:
        """Values of several derivatives at ``times`` at once: one (len(times), dof) per order.

        Every joint and order in one product per segment: the powers
        ``tau^k`` of each time against the stacked derivative coefficients
        (K, len(orders) * dof) of its segment (for sorted times each segment's
        samples are one slice; otherwise the coefficients are gathered per time).
        """
        t = times if _is_vector(times) else np.atleast_1d(np.asarray(times, dtype=float))
        c = self.coefficients
        segments, dof, k = c.shape
        rows = _derivative_rows(k, tuple(orders))
        idx = None
        if segments == 1:
            tau = t - self.breakpoints[0]
            # stacked[p, i * dof + j] = coefficient of tau^p in d^orders[i] q_j / dt^orders[i]
            stacked = (rows @ c[0].T).reshape(1, k, len(orders) * dof)
        else:
            idx = self.segment_of(t)
            tau = t - self.breakpoints[idx]
            stacked = (rows @ c.transpose(0, 2, 1)).reshape(segments, k, len(orders) * dof)
        power_rows = np.empty((k, t.size))  # tau^p, one contiguous row per power
        power_rows[0] = 1.0
        for power in range(1, k):
            np.multiply(power_rows[power - 1], tau, out=power_rows[power])
        powers = power_rows.T
        if idx is None:
            out = powers @ stacked[0]
        elif t.size < 2 or bool(np.all(idx[1:] >= idx[:-1])):
            out = np.empty((t.size, stacked.shape[2]))
            cuts = np.searchsorted(idx, np.arange(segments + 1)).tolist()
            for m in range(segments):
                lo, hi = cuts[m], cuts[m + 1]
                if hi > lo:
                    np.matmul(powers[lo:hi], stacked[m], out=out[lo:hi])
        else:
            out = np.einsum("nk,nkj->nj", powers, stacked[idx])
        return [out[:, i * dof : (i + 1) * dof] for i in range(len(orders))]

    def derivative(self, order: int = 1) -> PiecewisePolynomial:
        """The ``order``-th derivative as a piecewise polynomial (same coefficient length)."""
        return PiecewisePolynomial(
            self.breakpoints, derivative_coefficients(self.coefficients, order)
        )

    def _candidates(self, derivative: int) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
        """Local times where ``d^n q / dt^n`` can be extreme, its values there, and which are real.

        Both ends of every segment and the real roots inside it of the next
        derivative; each (M, dof, K + 1), NaN-padded times replaced by 0 and
        masked out.
        """
        d = derivative_coefficients(self.coefficients, derivative)  # (M, dof, K)
        dd = derivative_coefficients(self.coefficients, derivative + 1)
        h = np.diff(self.breakpoints)
        m_count, dof, k = d.shape
        taus = np.full((m_count, dof, k + 1), np.nan)
        taus[:, :, 0] = 0.0
        taus[:, :, 1] = h[:, None]
        flat_dd = dd.reshape(m_count * dof, k)
        flat_h = np.repeat(h, dof)
        roots = _batched_roots_in(flat_dd, flat_h)
        taus[:, :, 2 : 2 + roots.shape[1]] = roots.reshape(m_count, dof, -1)
        safe = np.nan_to_num(taus, nan=0.0)
        vals = np.zeros_like(safe)
        for power in range(k - 1, -1, -1):
            vals = vals * safe + d[:, :, power : power + 1]
        return safe, vals, ~np.isnan(taus)

    def max_abs(self, derivative: int) -> tuple[FloatArray, FloatArray]:
        """Exact largest |d^n q_j / dt^n| over the whole trajectory, per coordinate.

        Candidates are the segment ends and the real roots inside each segment
        of the next derivative. Returns (values, times), each of shape (dof,).
        """
        safe, vals, real = self._candidates(derivative)
        m_count, dof, slots = vals.shape
        vals = np.where(real, np.abs(vals), -np.inf)
        per_joint = np.transpose(vals, (1, 0, 2)).reshape(dof, -1)
        best = np.argmax(per_joint, axis=1)
        values = per_joint[np.arange(dof), best]
        seg, slot = np.unravel_index(best, (m_count, slots))
        times = self.breakpoints[seg] + np.transpose(safe, (1, 0, 2))[np.arange(dof), seg, slot]
        return values.astype(float), times.astype(float)

    def value_range(self, derivative: int = 0) -> tuple[FloatArray, FloatArray]:
        """Smallest and largest ``d^n q_j / dt^n`` over the whole trajectory, per coordinate.

        The candidates of :meth:`max_abs`; returns (lowest, highest), each (dof,).
        """
        _safe, vals, real = self._candidates(derivative)
        lowest = np.where(real, vals, np.inf).min(axis=(0, 2))
        highest = np.where(real, vals, -np.inf).max(axis=(0, 2))
        return lowest.astype(float), highest.astype(float)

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
            out[:, j, : c.shape[1]] = taylor_shift(c[seg], knots[:-1] - b[seg])
        return PiecewisePolynomial(knots, out)
