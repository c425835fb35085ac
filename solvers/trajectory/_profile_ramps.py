"""Building blocks of the time-optimal 1-D profiles (numba): phases, ramps, brakes.

A profile is a table of constant-jerk phases ``(duration, acceleration at its
start, jerk)``; ``jerk = inf`` in the limits means acceleration-limited only
(one phase of constant acceleration per velocity change, accelerations at the
ends not controlled).

- an *arc* moves the acceleration from ``a_from`` to ``a_to`` at full jerk
  (``|a_to - a_from| / j`` s), changing the velocity by
  ``|a_to - a_from| (a_from + a_to) / (2 j)``;
- a *ramp* is the fastest change of state ``(v_s, a_s) -> (v_e, a_e)`` of the
  velocity-acceleration pair alone: up to a peak (``+j, [hold], -j``) or down
  to a trough (``-j, [hold], +j``), the peak from the velocity change
  ``(2 p^2 - a_s^2 - a_e^2) / (2 j)``, held at the acceleration limit when it
  would exceed it;
- a *brake* brings a start outside the velocity or acceleration limit back
  within them first (the rules of Ruckig's ``brake.cpp``, Berscheid and
  Kröger 2021): jerk ``-j`` until the acceleration, or the velocity, is back
  within its limit, then (when needed) a phase at the acceleration limit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

__all__ = [
    "MAX_PHASES",
    "arc",
    "brake",
    "integrate",
    "peak_speed",
    "push",
    "ramp",
    "within_speed",
]

FloatArray = NDArray[np.float64]

#: phases of one joint's profile: a brake (2) and a motion (7)
MAX_PHASES = 9

_jit = numba.njit(cache=True, error_model="numpy")


@_jit
def push(out: FloatArray, n: int, h: float, a: float, jerk: float) -> int:
    """Append phase ``(h, a, jerk)`` when it has a positive duration."""
    if h > 0.0:
        out[n, 0] = h
        out[n, 1] = a
        out[n, 2] = jerk
        return n + 1
    return n


@_jit
def arc(out: FloatArray, n: int, a_from: float, a_to: float, j: float) -> int:
    """Append the full-jerk phase from acceleration ``a_from`` to ``a_to``."""
    return push(out, n, abs(a_to - a_from) / j, a_from, math.copysign(j, a_to - a_from))


@_jit
def _peak(dv: float, a_s: float, a_e: float, amax: float, j: float) -> tuple[float, float]:
    """Peak acceleration and hold of the ``+j, [hold], -j`` ramp changing the velocity by ``dv``.

    The smallest peak ``p >= max(a_s, a_e)`` (the fastest); NaN when none exists.
    """
    x = j * dv + 0.5 * (a_s * a_s + a_e * a_e)
    lowest = max(a_s, a_e)
    r = math.sqrt(max(x, 0.0))
    # rounding slack on the scale of the accelerations at hand (not of amax: a ramp whose
    # peak is far below 1e-12 amax, e.g. a 1e-45 m move, must not be rounded to no ramp)
    slack = 1e-12 * max(r, abs(lowest))
    if x < -1e-12 * (j * abs(dv) + 0.5 * (a_s * a_s + a_e * a_e)):
        return math.nan, math.nan
    if -r >= lowest - slack:
        p = max(-r, lowest)
    elif r >= lowest - slack:
        p = max(r, lowest)
    else:
        return math.nan, math.nan
    if p > amax:
        hold = (dv - (2.0 * amax * amax - a_s * a_s - a_e * a_e) / (2.0 * j)) / amax
        return amax, max(hold, 0.0)
    return p, 0.0


@_jit
def ramp(
    out: FloatArray,
    n: int,
    v_s: float,
    a_s: float,
    v_e: float,
    a_e: float,
    amax: float,
    j: float,
    shape: int,
) -> int:
    """Append the ramp ``(v_s, a_s) -> (v_e, a_e)``; returns the phase count or -1.

    ``shape``: +1 through a peak, -1 through a trough, 0 the faster of the two.
    Without a jerk limit: one phase of ``+-amax`` (the accelerations are ignored).
    """
    dv = v_e - v_s
    if math.isinf(j):
        if dv == 0.0:
            return n
        return push(out, n, abs(dv) / amax, math.copysign(amax, dv), 0.0)
    best, peak, hold = math.inf, math.nan, 0.0
    if shape >= 0:
        p, h = _peak(dv, a_s, a_e, amax, j)
        if not math.isnan(p):
            best, peak, hold = (2.0 * p - a_s - a_e) / j + h, p, h
    if shape <= 0:
        q, h = _peak(-dv, -a_s, -a_e, amax, j)
        if not math.isnan(q) and (2.0 * q + a_s + a_e) / j + h < best:
            best, peak, hold = (2.0 * q + a_s + a_e) / j + h, -q, h
    if math.isnan(peak):
        return -1
    n = arc(out, n, a_s, peak, j)
    n = push(out, n, hold, peak, 0.0)
    return arc(out, n, peak, a_e, j)


@_jit
def integrate(
    table: FloatArray, first: int, stop: int, p: float, v: float, a: float
) -> tuple[float, float, float]:
    """The state ``(p, v, a)`` after phases ``first..stop-1`` from ``(p, v, a)``."""
    for k in range(first, stop):
        h, acc, jerk = table[k, 0], table[k, 1], table[k, 2]
        p += h * (v + h * (acc / 2.0 + h * jerk / 6.0))
        v += h * (acc + h * jerk / 2.0)
        a = acc + h * jerk
    return p, v, a


@_jit
def peak_speed(table: FloatArray, first: int, stop: int, v: float) -> float:
    """Largest ``|velocity|`` over phases ``first..stop-1`` from velocity ``v``, ``v`` excluded.

    The start is left out: after a brake it may still be above the limit,
    on its way down (as Ruckig's brake leaves it).
    """
    top = 0.0
    for k in range(first, stop):
        h, acc, jerk = table[k, 0], table[k, 1], table[k, 2]
        if jerk != 0.0:
            t = -acc / jerk
            if 0.0 < t < h:
                top = max(top, abs(v + t * (acc + t * jerk / 2.0)))
        v += h * (acc + h * jerk / 2.0)
        top = max(top, abs(v))
    return top


@_jit
def within_speed(table: FloatArray, first: int, stop: int, v: float, vmax: float) -> bool:
    """Whether ``|velocity| <= vmax`` over phases ``first..stop-1`` once it first holds.

    Until then (a start the brake left above the limit, on its way back) the
    speed may not grow beyond the start's. Checked at every phase end and every
    zero of the acceleration inside a phase (the speed is monotone in between).
    """
    bound = vmax * (1.0 + 1e-12)
    start = abs(v) * (1.0 + 1e-12)
    inside = abs(v) <= bound
    for k in range(first, stop):
        h, acc, jerk = table[k, 0], table[k, 1], table[k, 2]
        if jerk != 0.0:
            t = -acc / jerk
            if 0.0 < t < h:
                speed = abs(v + t * (acc + t * jerk / 2.0))
                if speed > (bound if inside else start):
                    return False
                inside = inside or speed <= bound
        v += h * (acc + h * jerk / 2.0)
        if abs(v) > (bound if inside else start):
            return False
        inside = inside or abs(v) <= bound
    return inside


@_jit
def _velocity_brake(
    out: FloatArray, v0: float, a0: float, vmax: float, amax: float, j: float
) -> int:
    """Jerk ``-j`` until the velocity is back at ``vmax`` (or the acceleration at ``-amax``)."""
    to_a_min = (a0 + amax) / j
    to_v_max = a0 / j + math.sqrt(max(0.0, a0 * a0 + 2.0 * j * (v0 - vmax))) / j
    to_v_min = a0 / j + math.sqrt(max(0.0, a0 * a0 / 2.0 + j * (v0 + vmax))) / j
    first = min(to_v_max, to_v_min)
    if to_a_min < first:
        v = v0 + to_a_min * (a0 - j * to_a_min / 2.0)
        hold = max(min((v - vmax) / amax, -amax / (2.0 * j) + (v + vmax) / amax), 0.0)
        n = push(out, 0, to_a_min, a0, -j)
        return push(out, n, hold, -amax, 0.0)
    return push(out, 0, first, a0, -j)


@_jit
def _acceleration_brake(
    out: FloatArray, v0: float, a0: float, vmax: float, amax: float, j: float
) -> int:
    """Jerk ``-j`` until the acceleration is back at ``amax`` (then maybe hold it)."""
    to_a_max = (a0 - amax) / j
    to_a_zero = a0 / j
    v_at_a_max = v0 + to_a_max * (a0 - j * to_a_max / 2.0)
    v_at_a_zero = v0 + to_a_zero * (a0 - j * to_a_zero / 2.0)
    if v_at_a_zero > vmax:
        return _velocity_brake(out, v0, a0, vmax, amax, j)
    n = push(out, 0, to_a_max, a0, -j)
    if v_at_a_max < -vmax:
        to_v_min = -(v_at_a_max + vmax) / amax
        to_v_max = -amax / (2.0 * j) - (v_at_a_max - vmax) / amax
        n = push(out, n, max(min(to_v_min, to_v_max), 0.0), amax, 0.0)
    return n


@_jit
def _brake_positive(
    out: FloatArray, v0: float, a0: float, vmax: float, amax: float, j: float
) -> int:
    """The brake of a start heading out of the limits upwards (0 phases when none is needed)."""
    if a0 > amax:
        return _acceleration_brake(out, v0, a0, vmax, amax, j)
    if (v0 > vmax and v0 - a0 * a0 / (2.0 * j) > -vmax) or (
        a0 > 0.0 and v0 + a0 * a0 / (2.0 * j) > vmax
    ):
        return _velocity_brake(out, v0, a0, vmax, amax, j)
    return 0


@_jit
def brake(out: FloatArray, v0: float, a0: float, vmax: float, amax: float, j: float) -> int:
    """Phases that bring ``(v0, a0)`` within ``|v| <= vmax``, ``|a| <= amax`` (0 if it is)."""
    if math.isinf(j):
        if abs(v0) <= vmax:
            return 0
        return push(out, 0, (abs(v0) - vmax) / amax, -math.copysign(amax, v0), 0.0)
    if a0 < -amax or (a0 <= amax and _brake_positive(out, v0, a0, vmax, amax, j) == 0):
        n = _brake_positive(out, -v0, -a0, vmax, amax, j)
        for k in range(n):
            out[k, 1], out[k, 2] = -out[k, 1], -out[k, 2]
        return n
    return _brake_positive(out, v0, a0, vmax, amax, j)
