"""Compiled floating-point kernels of the certificate, each value with its error bound.

The certificate's own polynomial arithmetic (shared with no solver): derivative
coefficients by falling factorials, Horner evaluation in local time, and the real
stationary points of a segment by root isolation (the roots of each derivative
split the segment into intervals where the next one is monotone; a sign change
is bisected to the last bit). No eigenvalues, no trimming of tiny coefficients.

Error bound (``docs/certificate.md``): for ``K`` coefficients, a value computed here
is within ``bound_factor(K) * S`` of the exact value of the returned polynomial at
the exact point, ``S = sum_k |a_k| |tau|^k`` its terms' size (Horner's
``gamma_2n``, one rounding for each derivative coefficient, one for ``tau = t - t_m``).
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.certificate._checks import UNIT_ROUNDOFF

__all__ = ["bound_factor", "extrema"]


@functools.cache
def bound_factor(k: int, extremum: bool = False) -> float:
    """The factor of ``S`` in the error bound of a value of a K-coefficient polynomial.

    An extremum adds ``2 K u`` for its located stationary point (the bisection
    bracket is one ulp of ``u = tau / h``; the value moves by at most
    ``|q'| h`` per unit of ``u``, and ``|q'| h <= K S``).
    """
    return 1.01 * (3 * k + 2 + (2 * k if extremum else 0)) * UNIT_ROUNDOFF


@numba.njit(cache=True)
def _derivative(c: NDArray[np.float64], m: int, j: int, d: int, out: NDArray[np.float64]) -> int:
    """``out[k] = c[m, j, k + d] (k + d)! / k!``; returns the count ``K - d`` (may be <= 0)."""
    n = c.shape[2] - d
    for k in range(max(n, 0)):
        f = 1.0
        for i in range(d):
            f *= k + d - i
        out[k] = c[m, j, k + d] * f
    return n


@numba.njit(cache=True)
def _horner(a: NDArray[np.float64], n: int, x: float) -> tuple[float, float]:
    """Value of ``sum_k a_k x^k`` (k < n) and its size ``sum_k |a_k| |x|^k``."""
    v = 0.0
    s = 0.0
    ax = abs(x)
    for k in range(n - 1, -1, -1):
        v = v * x + a[k]
        s = s * ax + abs(a[k])
    return v, s


@numba.njit(cache=True)
def _unit_value(p: NDArray[np.float64], n: int, u: float) -> float:
    v = 0.0
    for k in range(n - 1, -1, -1):
        v = v * u + p[k]
    return v


@numba.njit(cache=True)
def _bisect(p: NDArray[np.float64], n: int, lo: float, hi: float, flo: float) -> float:
    """A root of ``p`` in (lo, hi) where ``p(lo)`` and ``p(hi)`` differ in sign."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        fm = _unit_value(p, n, mid)
        if fm == 0.0:
            return mid
        if (fm > 0.0) == (flo > 0.0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


@numba.njit(cache=True)
def _stationary(
    b: NDArray[np.float64], n: int, out: NDArray[np.float64], work: NDArray[np.float64]
) -> int:
    """Roots in (0, 1) of the derivative of ``sum_k b_k u^k``; returns how many (in ``out``).

    ``work``: scratch of shape (K + 3, K + 2) for K >= n.
    """
    deg = n - 1  # degree of b
    if deg < 2:
        return 0
    # chain[r] = coefficients of the (r + 1)-th derivative of b, r = 0 .. deg - 2
    chain = work[: deg - 1]
    roots = work[-2]
    splits = work[-1]
    for k in range(1, n):
        chain[0, k - 1] = b[k] * k
    for r in range(1, deg - 1):
        for k in range(1, n - r):
            chain[r, k - 1] = chain[r - 1, k] * k
    count = 0
    top = deg - 2  # chain[top] is linear: r0 + r1 u
    if chain[top, 1] != 0.0:
        root = -chain[top, 0] / chain[top, 1]
        if 0.0 < root < 1.0:
            roots[0] = root
            count = 1
    for r in range(top - 1, -1, -1):
        ns = 0
        splits[ns] = 0.0
        ns += 1
        for i in range(count):
            splits[ns] = roots[i]
            ns += 1
        splits[ns] = 1.0
        ns += 1
        size = n - 1 - r
        count = 0
        flo = _unit_value(chain[r], size, splits[0])
        for i in range(ns - 1):
            lo, hi = splits[i], splits[i + 1]
            fhi = _unit_value(chain[r], size, hi)
            if flo == 0.0 and lo > 0.0:
                roots[count] = lo
                count += 1
            elif (flo > 0.0 and fhi < 0.0) or (flo < 0.0 and fhi > 0.0):
                roots[count] = _bisect(chain[r], size, lo, hi, flo)
                count += 1
            flo = fhi
    for i in range(count):
        out[i] = roots[i]
    return count


@numba.njit(cache=True)
def extrema(
    t: NDArray[np.float64], c: NDArray[np.float64], d: int
) -> tuple[
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.int64],
    NDArray[np.float64],
    NDArray[np.float64],
]:
    """Per joint: max of ``q^(d)``, its segment and local time; the min likewise; ``S``.

    The candidates of each segment are its ends and the stationary points of
    ``q^(d)`` in between; the returned size is the largest ``sum |a_k| h^k`` over
    the joint's segments (it bounds ``S`` at every candidate). A non-finite value
    makes the max ``inf``.
    """
    segments, dof, k = c.shape
    a = np.zeros(k)
    b = np.zeros(k)
    inner = np.zeros(k + 1)
    work = np.zeros((k + 3, k + 2))
    hi_v = np.full(dof, -np.inf)
    lo_v = np.full(dof, np.inf)
    hi_m = np.zeros(dof, dtype=np.int64)
    lo_m = np.zeros(dof, dtype=np.int64)
    hi_tau = np.zeros(dof)
    lo_tau = np.zeros(dof)
    size = np.zeros(dof)
    for m in range(segments):
        h = t[m + 1] - t[m]
        for j in range(dof):
            n = _derivative(c, m, j, d, a)
            if n <= 0:
                n = 1
                a[0] = 0.0
            count = 0
            if n == 3:  # a quadratic: its one stationary point, as _stationary computes it
                slope = a[1] * h
                curve = a[2] * (h * h) * 2.0
                if curve != 0.0:
                    root = -slope / curve
                    if 0.0 < root < 1.0:
                        inner[0] = root
                        count = 1
            elif n > 3:  # a linear or constant piece has no stationary point inside
                power = 1.0
                for i in range(n):
                    b[i] = a[i] * power
                    power *= h
                count = _stationary(b, n, inner, work)
            for i in range(count + 2):
                tau = 0.0 if i == 0 else (h if i == 1 else inner[i - 2] * h)
                v, s = _horner(a, n, tau)
                if i == 1:  # the terms' size at the segment's end bounds it everywhere
                    size[j] = max(size[j], s)
                if not np.isfinite(v):
                    v = np.inf
                if v > hi_v[j]:
                    hi_v[j], hi_m[j], hi_tau[j] = v, m, tau
                if v < lo_v[j]:
                    lo_v[j], lo_m[j], lo_tau[j] = v, m, tau
    return hi_v, hi_m, hi_tau, lo_v, lo_m, lo_tau, size
