"""Compiled check tables: tolerances, residuals and decisions for whole arrays of checks.

These turn the kernel's values and error bounds into what a check states
(``docs/certificate.md``), for every check of one kind in one call, so the
Python side only assembles the lines. Flags mark the entries whose float error
bound cannot decide ``ok`` (``unsure``) or is not small against the tolerance
(``refine``): those few are recomputed exactly by the caller.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.certificate._kernel import _derivative, _horner, extrema
from solvers.certificate._scales import scales_from_points

__all__ = [
    "finite_and_increasing",
    "jump_summary",
    "jump_table",
    "limit_table",
    "survey",
    "value_table",
]

_U = 2.0**-53


@numba.njit(cache=True)
def finite_and_increasing(t: NDArray[np.float64], c: NDArray[np.float64]) -> bool:
    """Every coefficient and breakpoint finite, breakpoints strictly increasing."""
    for i in range(t.size):
        if not np.isfinite(t[i]) or (i > 0 and not t[i] > t[i - 1]):
            return False
    return bool(np.all(np.isfinite(c)))


@numba.njit(cache=True)
def value_table(
    t: NDArray[np.float64],
    c: NDArray[np.float64],
    points: tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]],
    rule: tuple[float, float, float, NDArray[np.float64]],
) -> NDArray[np.float64]:
    """Rows (value, residual, tolerance, scale, error, segment, capped, ok, unsure, refine).

    ``points``: times, joints, orders, expected values; ``rule``: base tolerance,
    the Horner error factor, the precision fraction and the caps per order.
    """
    times, joints, orders, expected = points
    base, factor, precision, caps = rule
    n = times.size
    out = np.zeros((10, n))
    a = np.zeros(c.shape[2])
    segments = c.shape[0]
    for i in range(n):
        m = np.searchsorted(t, times[i], side="right") - 1
        m = min(max(m, 0), segments - 1)
        count = _derivative(c, m, joints[i], orders[i], a)
        value, size = _horner(a, count, times[i] - t[m])
        scale = max(1.0, abs(expected[i]), size)
        cap = caps[min(orders[i], caps.size - 1)]
        tol = min(base * scale, cap)
        error = factor * size
        residual = abs(value - expected[i])
        finite = np.isfinite(value)
        out[0, i], out[1, i], out[2, i], out[3, i], out[4, i] = value, residual, tol, scale, error
        out[5, i] = m
        out[6, i] = 1.0 if base * scale > cap else 0.0
        out[7, i] = 1.0 if finite and residual <= tol else 0.0
        unsure = finite and abs(residual - tol) <= error + _U * residual
        out[8, i] = 1.0 if unsure else 0.0
        out[9, i] = 1.0 if unsure or (finite and error > precision * tol) else 0.0
    return out


@numba.njit(cache=True)
def jump_table(
    t: NDArray[np.float64], c: NDArray[np.float64], d: int, rule: tuple[float, float, float, float]
) -> NDArray[np.float64]:
    """Planes (gap, error, ok, tolerance, scale, capped, unsure, refine), each (M - 1, dof).

    ``rule``: base tolerance, Horner error factor, precision fraction, cap of order d.
    """
    base, factor, precision, cap = rule
    segments, dof, k = c.shape
    a = np.zeros(k)
    out = np.zeros((8, max(segments - 1, 0), dof))
    fact = 1.0  # d!, as _derivative forms it (the tau^0 coefficient of the d-th derivative)
    for i in range(d):
        fact *= d - i
    for m in range(segments - 1):
        h = t[m + 1] - t[m]
        for j in range(dof):
            n = _derivative(c, m, j, d, a)
            left, size = _horner(a, n, h)
            right = c[m + 1, j, d] * fact if n > 0 else 0.0
            gap = abs(left - right)
            scale = max(1.0, size, abs(left), abs(right))
            tol = min(base * scale, cap)
            error = factor * (size + abs(right)) + _U * gap
            finite = np.isfinite(gap)
            unsure = finite and abs(gap - tol) <= error
            out[0, m, j], out[1, m, j], out[3, m, j], out[4, m, j] = gap, error, tol, scale
            out[2, m, j] = 1.0 if finite and gap <= tol else 0.0
            out[5, m, j] = 1.0 if base * scale > cap else 0.0
            out[6, m, j] = 1.0 if unsure else 0.0
            out[7, m, j] = 1.0 if unsure or (finite and error > precision * tol) else 0.0
    return out


@numba.njit(cache=True)
def jump_summary(planes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per joint, rows: knot of the largest jump, its error, all ok, and more.

    Rows 0-3: the largest-jump knot ``w``, the error of the largest jump
    (``max(E_w, max_m (g_m + E_m) - g_w)``: the exact largest jump is within it),
    all knots ok, the failing knot furthest beyond its tolerance (or -1); rows
    4-8: gap, ok, tolerance, scale and capped at ``w``; row 9: 1 where a resolved
    largest jump (``g_w > 10 E_w`` and above 1e-5 of its tolerance, i.e. more than
    rounding) has rivals whose error bound could make them
    larger (they are marked in ``planes[7]`` for exact recomputation).
    """
    knots, dof = planes.shape[1], planes.shape[2]
    out = np.zeros((10, dof))
    if knots == 0:  # no interior knot: nothing jumps (and no plane to read)
        out[2] = 1.0
        out[3] = -1.0
        return out
    for j in range(dof):
        worst, best = 0, -1.0
        ratio_at, ratio = -1, -1.0
        all_ok = True
        for m in range(knots):
            gap = planes[0, m, j]
            g = np.inf if not np.isfinite(gap) else gap
            if g > best:
                worst, best = m, g
            if planes[2, m, j] == 0.0:
                all_ok = False
                r = np.inf if planes[3, m, j] == 0.0 else g / planes[3, m, j]
                if r > ratio:
                    ratio_at, ratio = m, r
        err = planes[1, worst, j]
        resolved = best > 10.0 * err and best > 1e-5 * planes[3, worst, j]
        for m in range(knots):
            reach = planes[0, m, j] + planes[1, m, j] - best
            err = max(err, reach)
            exact = planes[1, m, j] <= 2.3e-16 * planes[0, m, j]
            if resolved and m != worst and reach > 0.0 and not exact:
                planes[7, m, j] = 1.0
                out[9, j] = 1.0
        out[0, j], out[1, j], out[2, j], out[3, j] = worst, err, 1.0 if all_ok else 0.0, ratio_at
        gap = planes[0, worst, j]
        out[4, j] = gap if np.isfinite(gap) else np.nan
        for row in range(4):
            out[5 + row, j] = planes[(2, 3, 4, 5)[row], worst, j]
    return out


@numba.njit(cache=True)
def limit_table(
    t: NDArray[np.float64],
    c: NDArray[np.float64],
    d: int,
    limit: NDArray[np.float64],
    rule: tuple[float, float],
) -> NDArray[np.float64]:
    """Rows (peak, time, segment, tau, error, tolerance, scale, near, excess, ok) per joint.

    ``rule``: base tolerance and the extremum error factor. ``near``: the float
    bound cannot decide ``ok`` (the caller evaluates that extremum exactly);
    ``excess = max(0, peak + error - limit)`` and ``ok = excess <= tolerance``
    as measured (final unless ``near`` or a lower derivative jumps).
    """
    base, factor = rule
    hi, hi_m, hi_tau, lo, lo_m, lo_tau, size = extrema(t, c, d)
    dof = limit.size
    out = np.zeros((10, dof))
    for j in range(dof):
        upper = hi[j] >= -lo[j]
        peak = hi[j] if upper else -lo[j]
        m = hi_m[j] if upper else lo_m[j]
        tau = hi_tau[j] if upper else lo_tau[j]
        error = factor * size[j]
        scale = max(1.0, limit[j])
        tol = base * scale
        out[0, j], out[1, j], out[2, j], out[3, j] = peak, t[m] + tau, m, tau
        out[4, j], out[5, j], out[6, j] = error, tol, scale
        near = np.isfinite(peak) and abs(peak + error - limit[j] - tol) <= 2.0 * error
        out[7, j] = 1.0 if near else 0.0
        excess = max(0.0, peak + error - limit[j])
        out[8, j] = excess
        out[9, j] = 1.0 if excess <= tol else 0.0
    return out


@numba.njit(cache=True)
def survey(
    t: NDArray[np.float64],
    c: NDArray[np.float64],
    times: NDArray[np.float64],
    joints: NDArray[np.int64],
    orders: NDArray[np.int64],
    expected: NDArray[np.float64],
    rule: NDArray[np.float64],
    jump_orders: int,
    limit_orders: NDArray[np.int64],
    bounds: NDArray[np.float64],
) -> tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
]:
    """Every table of one answer in one call: scales, values, jump planes and summaries, limits.

    Plain arrays only (a tuple argument costs more to dispatch than the work).
    ``times, joints, orders, expected``: the promised values; ``rule``: base
    tolerance, Horner and extremum error factors, precision fraction, cap
    fraction, the largest finite |position bound|, the number of scale orders and
    the motion's duration; ``jump_orders``: derivatives 0 .. jump_orders - 1 get
    jump planes; ``limit_orders``, ``bounds``: the orders with limits and the
    limits (L, dof). Returns the request's scales ``R_d``, the value table, the
    jump planes and summaries, the limit tables and per limit order
    ``(measured, all ok)``: ``measured`` = 1 when its lines stand as measured
    (every joint's limit and peak finite, no peak near the edge, and no lower
    derivative with a knot beyond its tolerance or marked for an exact look),
    ``all ok`` = every joint's ``ok`` row; and per jump order ``(marked,
    measured)``: ``marked`` = 1 when a knot is marked for an exact look,
    ``measured`` = 1 when none is and every knot of every joint is within its
    tolerance with no reported knot capped (its lines stand as measured).
    """
    base, factor, extremum, precision = rule[0], rule[1], rule[2], rule[3]
    points = (times, joints, orders, expected)
    scales = scales_from_points(points, (limit_orders, bounds), rule[5], int(rule[6]), rule[7])
    caps = rule[4] * scales
    values = value_table(t, c, points, (base, factor, precision, caps))
    segments, dof = c.shape[0], c.shape[1]
    planes = np.zeros((jump_orders, 8, max(segments - 1, 0), dof))
    summaries = np.zeros((jump_orders, 10, dof))
    jump_flags = np.zeros((jump_orders, 2))
    for d in range(jump_orders):
        cap = caps[min(d, caps.size - 1)]
        planes[d] = jump_table(t, c, d, (base, factor, precision, cap))
        summaries[d] = jump_summary(planes[d])
        marked = False
        for m in range(segments - 1):
            for j in range(dof):
                if planes[d, 7, m, j] != 0.0:
                    marked = True
        measured = not marked
        for j in range(dof):
            if summaries[d, 2, j] == 0.0 or summaries[d, 8, j] != 0.0:
                measured = False
        jump_flags[d, 0] = 1.0 if marked else 0.0
        jump_flags[d, 1] = 1.0 if measured else 0.0
    tables = np.zeros((limit_orders.size, 10, dof))
    flags = np.zeros((limit_orders.size, 2))
    for i in range(limit_orders.size):
        d = limit_orders[i]
        table = limit_table(t, c, d, bounds[i], (base, extremum))
        tables[i] = table
        measured = True
        for j in range(dof):
            if not (np.isfinite(bounds[i, j]) and np.isfinite(table[0, j])) or table[7, j]:
                measured = False
        if segments > 1:
            for e in range(min(d, jump_orders)):
                for m in range(segments - 1):
                    for j in range(dof):
                        if planes[e, 2, m, j] == 0.0 or planes[e, 7, m, j] != 0.0:
                            measured = False
        flags[i, 0] = 1.0 if measured else 0.0
        flags[i, 1] = 1.0 if np.all(table[9] == 1.0) else 0.0
    return scales, values, planes, summaries, tables, flags, jump_flags
