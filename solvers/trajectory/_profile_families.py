"""One-parameter families of time-optimal 1-D profiles (numba), and their residuals.

Without a velocity plateau a time-optimal jerk-limited profile has at most
three full-jerk arcs (``+j, -j, +j`` or the mirror), with holds at the
acceleration limit. Each such profile is a member of one of these families,
each fixed by one scalar ``x`` once the end states are given:

- ``CRUISE`` (``x = vc``): ramp ``(v0, a0) -> (vc, 0)``, a cruise at ``vc``, ramp
  ``(vc, 0) -> (vf, af)``: every profile whose acceleration crosses zero in its
  middle arc (and every profile with a plateau, ``vc = +-vmax``);
- ``END_ARC`` (``x`` = the last extreme acceleration): ramp ``(v0, a0) -> (v1, x)``
  through a peak (``sign`` +1) or a trough (-1), then the single arc ``x -> af``;
- ``START_ARC`` (``x`` = the first extreme acceleration): the single arc
  ``a0 -> x``, then ramp ``(v1, x) -> (vf, af)`` through a trough (``sign`` +1)
  or a peak (-1).

Profiles of a given duration (not time-optimal) also hold the acceleration
at a free level ``x`` below the limit, fixed by ``x`` with the duration:

- ``HOLD_END`` (``x`` = the held acceleration): the arc ``a0 -> e`` to an
  extreme ``e`` (a peak for ``sign`` +1, a trough for -1), the arc ``e -> x``,
  the hold at ``x``, the arc ``x -> af``; ``e`` and the hold follow from the
  goal velocity and the duration (an extreme beyond the limit is held at it);
- ``HOLD_START``: its mirror in time, the arc ``a0 -> x``, the hold, the arcs
  ``x -> e -> af``.

The residuals whose roots are wanted: the distance the profile covers minus
the distance asked for (no cruise), and for ``EXCESS`` (the ``CRUISE`` family
with the cruise set by the distance) the total time minus a given duration.

``params``: ``v0, a0, vf, af, vmax, amax, jmax, distance, duration, sign``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_ramps import MAX_PHASES, arc, integrate, push, ramp

__all__ = [
    "CRUISE",
    "END_ARC",
    "EXCESS",
    "HOLD_END",
    "HOLD_START",
    "START_ARC",
    "build",
    "params",
    "residual",
    "residual_into",
]

FloatArray = NDArray[np.float64]

CRUISE, EXCESS, END_ARC, START_ARC, HOLD_END, HOLD_START = 0, 1, 2, 3, 4, 5

_jit = numba.njit(cache=True, error_model="numpy")


@_jit
def params(
    v0: float,
    a0: float,
    vf: float,
    af: float,
    vmax: float,
    amax: float,
    j: float,
    distance: float,
    duration: float,
    sign: float,
) -> FloatArray:
    """The parameter vector of :func:`build` and :func:`residual`."""
    out = np.empty(10)
    out[0], out[1], out[2], out[3], out[4] = v0, a0, vf, af, vmax
    out[5], out[6], out[7], out[8], out[9] = amax, j, distance, duration, sign
    return out


@_jit
def _held_extreme(kind: int, x: float, par: FloatArray) -> float:
    """``HOLD_END`` / ``HOLD_START``'s extreme acceleration ``e`` at the hold ``x``; NaN: none.

    From the goal velocity and the duration, ``e^2 - 2 x e + k = 0`` with
    ``sign (e - x) >= 0``; whether ``e`` is beyond the pair's other end is not checked.
    """
    v0, a0, vf, af, j, duration, s = par[0], par[1], par[2], par[3], par[6], par[8], par[9]
    near, far = (af, a0) if kind == HOLD_END else (a0, af)  # the single arc's end, the pair's
    single = abs(near - x)
    k = -0.5 * (far * far + x * x) + x * (far + x)
    k += s * (x * duration * j - x * single + 0.5 * single * (x + near) - (vf - v0) * j)
    disc = x * x - k
    return math.nan if disc < 0.0 else x + s * math.sqrt(disc)


@_jit
def _held(out: FloatArray, kind: int, x: float, e: float, par: FloatArray) -> int:
    """``HOLD_END`` / ``HOLD_START``'s profile through the hold ``x`` and the extreme ``e``.

    An extreme beyond the limit (or none) is clamped to it and held there: the
    two holds then follow linearly from the goal velocity and the duration.
    """
    v0, a0, vf, af, amax, j, duration, s = (
        par[0],
        par[1],
        par[2],
        par[3],
        par[5],
        par[6],
        par[8],
        par[9],
    )
    near, far = (af, a0) if kind == HOLD_END else (a0, af)
    if abs(x) > amax:
        return -1
    single = abs(near - x)
    at_limit = 0.0
    if math.isnan(e) or abs(e) > amax:
        e = s * amax
        if e == x:
            return -1
        rest = duration - (single + s * (2.0 * e - far - x)) / j
        dv = vf - v0 - (s * (2.0 * e * e - far * far - x * x) + single * (x + near)) / (2.0 * j)
        at_limit = (dv - x * rest) / (e - x)
        if at_limit < 0.0:
            return -1
    elif s * (e - far) < 0.0:
        return -1
    hold = duration - (single + s * (2.0 * e - far - x)) / j - at_limit
    if hold < 0.0:
        return -1
    if kind == HOLD_END:
        n = arc(out, 0, a0, e, j)
        n = push(out, n, at_limit, e, 0.0)
        n = arc(out, n, e, x, j)
        n = push(out, n, hold, x, 0.0)
        return arc(out, n, x, af, j)
    n = arc(out, 0, a0, x, j)
    n = push(out, n, hold, x, 0.0)
    n = arc(out, n, x, e, j)
    n = push(out, n, at_limit, e, 0.0)
    return arc(out, n, e, af, j)


@_jit
def build(out: FloatArray, kind: int, x: float, cruise: float, par: FloatArray) -> int:
    """Family ``kind``'s member at ``x`` into ``out`` (``cruise`` [s] for ``CRUISE``); -1: none."""
    v0, a0, vf, af, amax, j, sign = par[0], par[1], par[2], par[3], par[5], par[6], par[9]
    if kind <= EXCESS:  # CRUISE or EXCESS
        n = ramp(out, 0, v0, a0, x, 0.0, amax, j, 0)
        if n < 0:
            return -1
        n = push(out, n, cruise, 0.0, 0.0)
        return ramp(out, n, x, 0.0, vf, af, amax, j, 0)
    if kind >= HOLD_END:
        return _held(out, kind, x, _held_extreme(kind, x, par), par)
    if kind == END_ARC:
        if sign * (af - x) < 0.0:
            return -1
        v1 = vf - abs(af - x) * (x + af) / (2.0 * j)
        n = ramp(out, 0, v0, a0, v1, x, amax, j, int(sign))
        return -1 if n < 0 else arc(out, n, x, af, j)
    if sign * (x - a0) < 0.0:
        return -1
    v1 = v0 + abs(x - a0) * (a0 + x) / (2.0 * j)
    n = arc(out, 0, a0, x, j)
    return ramp(out, n, v1, x, vf, af, amax, j, -int(sign))


@_jit
def _cruise_of(built: FloatArray, n: int, x: float, par: FloatArray) -> float:
    """The cruise [s] at ``vc = x`` completing the distance after the ramps ``built``.

    NaN when negative or none (``x = 0``).
    """
    if n < 0 or x == 0.0:
        return math.nan
    covered, _, _ = integrate(built, 0, n, 0.0, par[0], par[1])
    cruise = (par[7] - covered) / x
    return cruise if cruise >= -1e-12 * max(1.0, par[8]) else math.nan


@_jit
def cruise_time(x: float, par: FloatArray) -> float:
    """The cruise [s] at ``vc = x`` that completes the distance (NaN when negative or none)."""
    scratch = np.empty((MAX_PHASES, 3))
    return _cruise_of(scratch, build(scratch, CRUISE, x, 0.0, par), x, par)


@_jit
def residual(kind: int, x: float, par: FloatArray) -> float:
    """The function whose roots in ``x`` are wanted (NaN = outside its domain)."""
    return residual_into(np.empty((MAX_PHASES, 3)), kind, x, par)


@_jit
def residual_into(scratch: FloatArray, kind: int, x: float, par: FloatArray) -> float:
    """:func:`residual`, its member built into ``scratch`` (``(MAX_PHASES, 3)``): no allocation."""
    n = build(scratch, kind, x, 0.0, par)
    if n < 0:
        return math.nan
    if kind == EXCESS:  # the ramps just built, and the cruise that completes the distance
        cruise = _cruise_of(scratch, n, x, par)
        if math.isnan(cruise):
            return math.nan
        return scratch[:n, 0].sum() + cruise - par[8]
    covered, _, _ = integrate(scratch, 0, n, 0.0, par[0], par[1])
    return covered - par[7]
