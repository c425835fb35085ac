"""Roots of the profile families' residuals (numba): sample grids and Brent's method.

Roots are bracketed on a sample grid of the family parameter and refined by
Brent's method (scipy's ``brentq`` with ``xtol = rtol = 1e-15``, ported).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_families import residual_into
from solvers.trajectory._profile_ramps import MAX_PHASES

__all__ = [
    "acceleration_grid",
    "brackets",
    "brentq",
    "brentq_into",
    "merged",
    "roots",
    "speed_grid",
]

FloatArray = NDArray[np.float64]

_jit = numba.njit(cache=True, error_model="numpy")


@_jit
def brentq(kind: int, xa: float, xb: float, fa: float, fb: float, par: FloatArray) -> float:
    """Brent's method as scipy's ``brentq`` (xtol = rtol = 1e-15), bracket ``fa fb < 0``."""
    return brentq_into(np.empty((MAX_PHASES, 3)), kind, xa, xb, fa, fb, par)


@_jit
def brentq_into(
    scratch: FloatArray, kind: int, xa: float, xb: float, fa: float, fb: float, par: FloatArray
) -> float:
    """:func:`brentq` with ``scratch`` (``(MAX_PHASES, 3)``) for the residual's profile."""
    xtol = rtol = 1e-15
    xpre, xcur, fpre, fcur = xa, xb, fa, fb
    xblk = fblk = spre = scur = 0.0
    for _ in range(100):
        if fpre != 0.0 and fcur != 0.0 and (fpre < 0.0) != (fcur < 0.0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0.0 else -delta)
        fcur = residual_into(scratch, kind, xcur, par)
    return xcur


@_jit
def brackets(lo: float, hi: float) -> bool:
    """Whether residual values ``lo``, ``hi`` (finite, non-zero) bracket a root."""
    return (
        np.isfinite(lo) and np.isfinite(hi) and lo != 0.0 and hi != 0.0 and (lo < 0.0) != (hi < 0.0)
    )


@_jit
def roots(kind: int, grid: FloatArray, par: FloatArray) -> FloatArray:
    """Roots of family ``kind``'s residual bracketed on the sorted sample ``grid``."""
    scratch = np.empty((MAX_PHASES, 3))
    values = np.empty(grid.size)
    for k in range(grid.size):
        values[k] = residual_into(scratch, kind, grid[k], par)
    out = np.empty(2 * grid.size)
    n = 0
    for k in range(grid.size):
        if values[k] == 0.0:
            out[n] = grid[k]
            n += 1
    for k in range(grid.size - 1):
        lo, hi = values[k], values[k + 1]
        if brackets(lo, hi):
            out[n] = brentq_into(scratch, kind, grid[k], grid[k + 1], lo, hi, par)
            n += 1
    return out[:n]


@_jit
def _spread(knots: FloatArray, low: float, high: float, count: int) -> FloatArray:
    """``count + 2`` points between each pair of the sorted, clipped, distinct ``knots``."""
    edges = np.unique(np.minimum(np.maximum(knots, low), high))
    grid = np.empty(max(edges.size - 1, 1) * (count + 2))
    if edges.size < 2:
        grid[:] = edges[0]
        return grid
    # each pair as np.linspace(edges[e], edges[e + 1], count + 2) does it (start + i step, the
    # last point the stop itself): non-decreasing, so dropping every point not above the one
    # before is np.unique of the whole, without its sort
    n = 0
    for e in range(edges.size - 1):
        first, stop = edges[e], edges[e + 1]
        step = (stop - first) / (count + 1)
        for i in range(count + 2):
            x = stop if i == count + 1 else first + i * step
            if n == 0 or x > grid[n - 1]:
                grid[n] = x
                n += 1
    return grid[:n]


@_jit
def merged(first: FloatArray, second: FloatArray, third: FloatArray) -> FloatArray:
    """The distinct non-zero values of three ascending arrays, ascending (no sort)."""
    out = np.empty(first.size + second.size + third.size)
    i = k = m = n = 0
    while i < first.size or k < second.size or m < third.size:
        x = math.inf
        if i < first.size:
            x = first[i]
        if k < second.size and second[k] < x:
            x = second[k]
        if m < third.size and third[m] < x:
            x = third[m]
        if i < first.size and first[i] == x:
            i += 1
        elif k < second.size and second[k] == x:
            k += 1
        else:
            m += 1
        if x != 0.0 and (n == 0 or x > out[n - 1]):
            out[n] = x
            n += 1
    return out[:n]


@_jit
def speed_grid(par: FloatArray, count: int) -> FloatArray:
    """Cruise speeds in ``[-vmax, vmax]``, dense where the ramps change shape."""
    v0, a0, vf, af, vmax, amax, j = par[0], par[1], par[2], par[3], par[4], par[5], par[6]
    knots = np.empty(21)
    knots[0], knots[1], knots[2], knots[3], knots[4] = -vmax, vmax, v0, vf, 0.0
    n = 5
    if not math.isinf(j):
        w = amax * amax / j
        direct0 = v0 + a0 * abs(a0) / (2.0 * j)  # the ramp to zero acceleration in one arc
        directf = vf - af * abs(af) / (2.0 * j)
        for base in (v0, vf, direct0, directf):
            for offset in (-w, w, -(w - 0.5 * (a0 * a0 + af * af) / j)):
                knots[n] = base + offset
                n += 1
        knots[n] = direct0
        knots[n + 1] = directf
        n += 2
    return _spread(knots[:n], -vmax, vmax, count)


@_jit
def acceleration_grid(par: FloatArray, count: int) -> FloatArray:
    """Accelerations in ``[-amax, amax]`` for the arc families, dense near the end values."""
    a0, af, amax = par[1], par[3], par[5]
    knots = np.array([-amax, amax, 0.0, a0, af, 0.5 * (a0 + af)])
    return _spread(knots, -amax, amax, count)
