"""Compiled time-optimal 1-D profiles between two states, for all joints in one call (numba).

The family (see :mod:`solvers.trajectory._profiles` for the derivation): every
profile is ``ramp(v0 -> vc)``, a cruise at ``vc`` for ``tc >= 0`` and
``ramp(vc -> vf)``, where a ramp is the fastest velocity change from zero to
zero acceleration (one phase of ``+-a`` without a jerk limit; ``+j, 0, -j`` or
``+j, -j`` with one). A profile is at most 7 phases ``(duration, acceleration at
its start, jerk)``; ``jerk = inf`` means acceleration-limited only.

This module is the only implementation of the profile math: the Python facade
(:mod:`solvers.trajectory._profiles`) and the two-state planner
(:mod:`solvers.trajectory.time_optimal`) both call it. Everything is scalar
``float64`` code so that one call plans every joint without Python in the loop
(about a microsecond per joint); roots are bracketed on a sample grid and
refined by Brent's method (scipy's ``brentq``, ported).

Status codes of :func:`solve_two_state`: ``OK``; ``BLOCKED`` (``joint`` cannot
arrive exactly at the common duration); ``TOO_SHORT`` (a given duration is
below ``joint``'s minimum); ``NO_MOTION`` (every joint's minimum is below 1e-9 s
and no duration was given).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

__all__ = [
    "BLOCKED",
    "GIVEN",
    "MAX_PHASES",
    "NONE",
    "NO_MOTION",
    "OK",
    "SLOWEST",
    "TOO_SHORT",
    "fixed_time_phases",
    "minimum_time_phases",
    "plan_two_state",
    "solve_two_state",
    "stack_phases",
    "warm_up",
]

FloatArray = NDArray[np.float64]

MAX_PHASES = 7
#: modes of :func:`solve_two_state`
NONE, SLOWEST, GIVEN = 0, 1, 2
#: statuses of :func:`solve_two_state`
OK, BLOCKED, TOO_SHORT, NO_MOTION = 0, 1, 2, 3

_jit = numba.njit(cache=True, error_model="numpy")
_DISTANCE, _EXCESS = 0, 1


@_jit
def _ramp_time(dv: float, a: float, j: float) -> float:
    dv = abs(dv)
    if math.isinf(j):
        return dv / a
    if dv >= a * a / j:
        return dv / a + a / j
    return 2.0 * math.sqrt(dv / j)


@_jit
def _push(out: FloatArray, n: int, h: float, a: float, jerk: float) -> int:
    """Append phase ``(h, a, jerk)`` when it has a positive duration."""
    if h > 0.0:
        out[n, 0] = h
        out[n, 1] = a
        out[n, 2] = jerk
        return n + 1
    return n


@_jit
def _ramp(out: FloatArray, n: int, v_from: float, v_to: float, a: float, j: float) -> int:
    dv = v_to - v_from
    if dv == 0.0:
        return n
    s = 1.0 if dv > 0.0 else -1.0
    if math.isinf(j):
        return _push(out, n, abs(dv) / a, s * a, 0.0)
    if abs(dv) >= a * a / j:
        tj = a / j
        n = _push(out, n, tj, 0.0, s * j)
        n = _push(out, n, abs(dv) / a - tj, s * a, 0.0)
        return _push(out, n, tj, s * a, -s * j)
    tj = math.sqrt(abs(dv) / j)
    n = _push(out, n, tj, 0.0, s * j)
    return _push(out, n, tj, s * j * tj, -s * j)


@_jit
def _ramps(v0: float, vc: float, vf: float, a: float, j: float) -> tuple[float, float]:
    """(time, distance) of the two ramps through cruise speed ``vc``."""
    t1 = _ramp_time(vc - v0, a, j)
    t2 = _ramp_time(vf - vc, a, j)
    return t1 + t2, 0.5 * (v0 + vc) * t1 + 0.5 * (vc + vf) * t2


@_jit
def _through(
    out: FloatArray, v0: float, vc: float, cruise: float, vf: float, a: float, j: float
) -> int:
    n = _ramp(out, 0, v0, vc, a, j)
    n = _push(out, n, cruise, 0.0, 0.0)
    return _ramp(out, n, vc, vf, a, j)


@_jit
def _target(
    kind: int, vc: float, v0: float, vf: float, a: float, j: float, distance: float, duration: float
) -> float:
    """The function whose roots in ``vc`` are wanted (NaN = outside its domain).

    ``_DISTANCE``: ramp distance through ``vc`` minus ``distance`` (no cruise);
    ``_EXCESS``: total time through ``vc`` minus ``duration`` (cruise >= 0).
    """
    ramp_time, ramp_distance = _ramps(v0, vc, vf, a, j)
    if kind == _DISTANCE:
        return ramp_distance - distance
    if vc == 0.0:
        return math.nan
    cruise = (distance - ramp_distance) / vc
    return ramp_time + cruise - duration if cruise >= -1e-12 * duration else math.nan


@_jit
def _brentq(
    kind: int,
    xa: float,
    xb: float,
    fa: float,
    fb: float,
    v0: float,
    vf: float,
    a: float,
    j: float,
    distance: float,
    duration: float,
) -> float:
    """Brent's method as scipy's ``brentq`` (xtol = rtol = 1e-15), bracket ``fa fb < 0``."""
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
        fcur = _target(kind, xcur, v0, vf, a, j, distance, duration)
    return xcur


@_jit
def _roots(
    kind: int,
    speeds: FloatArray,
    v0: float,
    vf: float,
    a: float,
    j: float,
    distance: float,
    duration: float,
) -> FloatArray:
    """Roots of the ``kind`` function bracketed on the sorted sample grid ``speeds``."""
    values = np.empty(speeds.size)
    for k in range(speeds.size):
        values[k] = _target(kind, speeds[k], v0, vf, a, j, distance, duration)
    out = np.empty(2 * speeds.size)
    n = 0
    for k in range(speeds.size):
        if values[k] == 0.0:
            out[n] = speeds[k]
            n += 1
    for k in range(speeds.size - 1):
        lo, hi = values[k], values[k + 1]
        if (
            np.isfinite(lo)
            and np.isfinite(hi)
            and lo != 0.0
            and hi != 0.0
            and (lo < 0.0) != (hi < 0.0)
        ):
            out[n] = _brentq(
                kind, speeds[k], speeds[k + 1], lo, hi, v0, vf, a, j, distance, duration
            )
            n += 1
    return out[:n]


@_jit
def _sample_speeds(v0: float, vf: float, count: int, vmax: float, a: float, j: float) -> FloatArray:
    """Cruise speeds in ``[-vmax, vmax]``, dense where the ramp shape changes."""
    knots = np.array([-vmax, vmax, v0, vf, 0.0, v0, v0, vf, vf])
    n = 5
    if not math.isinf(j):
        w = a * a / j
        knots[5] -= w
        knots[6] += w
        knots[7] -= w
        knots[8] += w
        n = 9
    edges = np.unique(np.minimum(np.maximum(knots[:n], -vmax), vmax))
    grid = np.empty((edges.size - 1) * (count + 2))
    for e in range(edges.size - 1):
        grid[e * (count + 2) : (e + 1) * (count + 2)] = np.linspace(
            edges[e], edges[e + 1], count + 2
        )
    return np.unique(grid)


@_jit
def _rest_to_rest_peak(distance: float, a: float, j: float) -> float:
    """Peak speed of the no-cruise rest-to-rest profile over ``|distance|``."""
    d = abs(distance)
    if math.isinf(j):
        return math.sqrt(d * a)
    if d >= 2.0 * a**3 / j**2:
        return 0.5 * a * (-a / j + math.sqrt((a / j) ** 2 + 4.0 * d / a))
    return (d * d * j / 4.0) ** (1.0 / 3.0)


@_jit
def _rest_to_rest_cruise(distance: float, duration: float, a: float, j: float) -> float:
    """Cruise speed of the rest-to-rest profile of exactly ``duration`` (closed forms), or NaN.

    ``duration = ramp_time(vc) + distance / vc``; the smaller root keeps the
    cruise non-negative. NaN when the closed forms do not apply (the caller
    then brackets the root numerically).
    """
    # the smaller root of x^2 - b x + c = 0 as 2 c / (b + sqrt(b^2 - 4 c)): no cancellation
    # when the duration is long (b^2 >> 4 c), where (b - sqrt(...)) / 2 loses every digit
    if math.isinf(j):
        disc = (a * duration) ** 2 - 4.0 * a * distance
        return math.nan if disc < 0.0 else 2.0 * a * distance / (a * duration + math.sqrt(disc))
    lead = duration - a / j  # vc^2 / a - lead vc + distance = 0 when vc >= a^2 / j
    disc = lead * lead - 4.0 * distance / a
    if disc >= 0.0 and lead > 0.0:
        vc = 2.0 * distance / (lead + math.sqrt(disc))
        if vc >= a * a / j:
            return vc
    # vc < a^2 / j: g(x) = 2 x^3 / sqrt(j) - duration x^2 + distance = 0 with x = sqrt(vc);
    # g(x) = x^2 (T(vc) - duration) is concave and decreasing left of the fastest
    # peak, so Newton steps from x0 (where g <= 0) decrease monotonically to the root
    root_j = math.sqrt(j)
    x = min(math.sqrt(_rest_to_rest_peak(distance, a, j)), a / root_j)
    for _ in range(60):
        g = 2.0 * x**3 / root_j - duration * x * x + distance
        slope = 6.0 * x * x / root_j - 2.0 * duration * x
        if slope >= 0.0 or x <= 0.0:
            return math.nan
        step = g / slope
        x -= step
        if abs(step) <= 1e-13 * x:
            break
    residual = 2.0 * x**3 / root_j - duration * x * x + distance
    return x * x if abs(residual) <= 1e-12 * (distance + duration * x * x) else math.nan


@_jit
def minimum_time_phases(
    out: FloatArray,
    start: float,
    goal: float,
    v0: float,
    vf: float,
    vmax: float,
    a: float,
    j: float,
) -> int:
    """Fastest motion ``(start, v0) -> (goal, vf)`` into ``out`` (7, 3); returns the phase count.

    ``|v0|``, ``|vf|`` must not exceed ``vmax`` (the caller checks).
    """
    distance = goal - start
    if v0 == 0.0 and vf == 0.0:
        peak = math.copysign(min(_rest_to_rest_peak(distance, a, j), vmax), distance)
        if peak == 0.0:  # no distance (or one that underflows): no motion
            return 0
        _, ramp_distance = _ramps(0.0, peak, 0.0, a, j)
        return _through(out, 0.0, peak, max(0.0, (distance - ramp_distance) / peak), 0.0, a, j)
    best_time, best_vc, best_cruise = math.inf, 0.0, 0.0
    for vc in (vmax, -vmax):
        ramp_time, ramp_distance = _ramps(v0, vc, vf, a, j)
        cruise = (distance - ramp_distance) / vc
        if cruise >= 0.0 and (ramp_time + cruise, vc, cruise) < (best_time, best_vc, best_cruise):
            best_time, best_vc, best_cruise = ramp_time + cruise, vc, cruise
    speeds = _sample_speeds(v0, vf, 8, vmax, a, j)
    for vc in _roots(_DISTANCE, speeds, v0, vf, a, j, distance, 0.0):
        ramp_time, _ = _ramps(v0, vc, vf, a, j)
        if (ramp_time, vc, 0.0) < (best_time, best_vc, best_cruise):
            best_time, best_vc, best_cruise = ramp_time, vc, 0.0
    return _through(out, v0, best_vc, best_cruise, vf, a, j)


@_jit
def _solved(
    out: FloatArray, v0: float, vc: float, vf: float, duration: float, a: float, j: float
) -> int:
    """The profile through ``vc`` with the cruise set so that the total is ``duration``."""
    ramp_time, _ = _ramps(v0, vc, vf, a, j)
    return _through(out, v0, vc, max(0.0, duration - ramp_time), vf, a, j)


#: a re-solved rest-to-rest joint whose ramps would take under half this fraction of
#: the duration ramps over this fraction instead (see :func:`_gentle`)
GENTLE = 1e-9


@_jit
def _gentle(out: FloatArray, distance: float, duration: float, j: float) -> int:
    """Rest to rest in exactly ``duration`` with ramps of ``GENTLE duration`` (within the limits).

    A long duration and a short distance make the steepest ramps shorter than
    the time grid can hold at ``t ~ duration`` (a 1e-13 s ramp at t = 500 s is a
    few ulps): the distance they carry would be lost. Any gentler ramp is
    within the limits: with the steepest ramp time ``tr_0 < GENTLE duration / 2``
    at cruise speed ``vc_0``, the ramp time ``tr = GENTLE duration`` needs the
    acceleration ``vc / tr`` (or, with a jerk limit, a triangle of peak
    ``2 vc / tr`` and jerk ``4 vc / tr^2``) with ``vc = distance / (duration - tr)``
    barely above ``vc_0``, well below the limits that ``tr_0`` needed.
    """
    ramp = GENTLE * duration
    vc = distance / (duration - ramp)
    if math.isinf(j):
        return _through(out, 0.0, vc, duration - 2.0 * ramp, 0.0, abs(vc) / ramp, j)
    half = 0.5 * ramp
    n = _push(out, 0, half, 0.0, 4.0 * vc / ramp**2)
    n = _push(out, n, half, 2.0 * vc / ramp, -4.0 * vc / ramp**2)
    n = _push(out, n, duration - 2.0 * ramp, 0.0, 0.0)
    n = _push(out, n, half, 0.0, -4.0 * vc / ramp**2)
    return _push(out, n, half, -2.0 * vc / ramp, 4.0 * vc / ramp**2)


@_jit
def fixed_time_phases(
    out: FloatArray,
    start: float,
    goal: float,
    duration: float,
    v0: float,
    vf: float,
    vmax: float,
    a: float,
    j: float,
) -> int:
    """A motion of exactly ``duration`` in the same family into ``out``; -1 when none exists.

    The cruise speed is re-solved (not a uniform slow-down): the ramps stay as
    fast as the limits allow and the cruise is slower and longer.
    """
    distance = goal - start
    if v0 == 0.0 and vf == 0.0:
        if distance == 0.0:
            return _push(out, 0, duration, 0.0, 0.0)
        peak = math.copysign(min(_rest_to_rest_peak(distance, a, j), vmax), distance)
        at_peak = _target(_EXCESS, peak, v0, vf, a, j, distance, duration)
        if at_peak > 1e-12 * duration:
            return -1
        if at_peak >= 0.0:  # the minimum time itself (to rounding)
            return _solved(out, v0, peak, vf, duration, a, j)
        vc = _rest_to_rest_cruise(abs(distance), duration, a, j)
        if math.isnan(vc):
            tiny = peak * 1e-12
            at_tiny = _target(_EXCESS, tiny, v0, vf, a, j, distance, duration)
            if not at_tiny > 0.0:
                return -1
            vc = _brentq(_EXCESS, tiny, peak, at_tiny, at_peak, v0, vf, a, j, distance, duration)
        gentle = distance / (duration - GENTLE * duration)
        if _ramp_time(vc, a, j) < 0.5 * GENTLE * duration and abs(gentle) < vmax:
            return _gentle(out, distance, duration, j)
        return _solved(out, v0, math.copysign(abs(vc), distance), vf, duration, a, j)
    fine = _sample_speeds(v0, vf, 64, vmax, a, j)
    speeds = np.empty(2 * (fine.size + 40))
    speeds[: fine.size] = fine
    speeds[fine.size : fine.size + 40] = 10.0 ** np.linspace(-9.0, 0.0, 40) * vmax
    half = fine.size + 40
    speeds[half:] = -speeds[:half]
    speeds = np.unique(speeds)
    speeds = speeds[speeds != 0.0]
    roots = _roots(_EXCESS, speeds, v0, vf, a, j, distance, duration)
    if roots.size == 0:
        return -1
    vc = roots[np.argmin(np.abs(roots))]
    return _solved(out, v0, vc, vf, duration, a, j)


@_jit
def solve_two_state(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    vmax: FloatArray,
    amax: FloatArray,
    jmax: FloatArray,
    mode: int,
    duration: float,
) -> tuple[int, int, FloatArray, FloatArray, NDArray[np.int64]]:
    """Every joint's profile: ``(status, joint, minimum (dof,), phases (dof, 7, 3), counts)``.

    ``mode``: ``NONE`` each joint at its own minimum time; ``SLOWEST`` every joint
    re-solved to arrive at the slowest joint's minimum; ``GIVEN`` at ``duration``.
    ``joint`` is the joint a non-``OK`` status is about (else the slowest).
    """
    dof = start.size
    phases = np.zeros((dof, MAX_PHASES, 3))
    counts = np.zeros(dof, dtype=np.int64)
    minimum = np.zeros(dof)
    for q in range(dof):
        counts[q] = minimum_time_phases(
            phases[q], start[q], goal[q], v0[q], vf[q], vmax[q], amax[q], jmax[q]
        )
        minimum[q] = phases[q, : counts[q], 0].sum()
    slowest = int(np.argmax(minimum))
    if mode == NONE:
        return OK, slowest, minimum, phases, counts
    if mode == GIVEN and duration < minimum[slowest] * (1.0 - 1e-12):
        return TOO_SHORT, slowest, minimum, phases, counts
    if mode == SLOWEST:
        if minimum[slowest] < 1e-9:
            return NO_MOTION, slowest, minimum, phases, counts
        duration = minimum[slowest]
    for q in range(dof):
        if minimum[q] == duration:
            continue
        counts[q] = fixed_time_phases(
            phases[q], start[q], goal[q], duration, v0[q], vf[q], vmax[q], amax[q], jmax[q]
        )
        if counts[q] < 0:
            return BLOCKED, q, minimum, phases, counts
    return OK, slowest, minimum, phases, counts


@_jit
def _piece(
    breaks: FloatArray, top0: FloatArray, i: int, jerk_limited: bool
) -> tuple[float, float, float]:
    """Piece ``i``'s rounded duration, start acceleration and jerk.

    Its top coefficient (jerk with a jerk limit, else acceleration) takes the
    nominal top value from the piece's start to its end over that duration.
    """
    d = breaks[i + 1] - breaks[i]
    rate = (top0[i + 1] - top0[i]) / d
    if jerk_limited:
        return d, top0[i], rate
    return d, rate, 0.0


@_jit
def _forward(
    rows: FloatArray,
    breaks: FloatArray,
    top0: FloatArray,
    first: int,
    stop: int,
    p: float,
    v: float,
    jerk_limited: bool,
) -> tuple[float, float]:
    """Pieces ``first..stop-1`` from the state ``(p, v)`` forwards; returns the state reached."""
    for i in range(first, stop):
        d, a, jerk = _piece(breaks, top0, i, jerk_limited)
        rows[i, 0], rows[i, 1], rows[i, 2], rows[i, 3] = p, v, a / 2.0, jerk / 6.0
        p += d * (v + d * (a / 2.0 + d * jerk / 6.0))
        v += d * (a + d * jerk / 2.0)
    return p, v


@_jit
def _meet(
    rows: FloatArray,
    breaks: FloatArray,
    top0: FloatArray,
    meet: int,
    m: int,
    p: float,
    v: float,
    goal: float,
    vf: float,
    jerk_limited: bool,
) -> bool:
    """Pieces ``meet..m-1``: integrated back from ``(goal, vf)``, joined by piece ``meet``.

    Forward integration over rounded durations drifts from the nominal
    profile by ``v ulp(t)`` in position (2e-9 m at 335 m/s and t = 37 685 s).
    So the pieces after the constant piece ``meet`` are integrated backwards
    from the exact goal state, and ``meet`` becomes the cubic from the forward
    state ``(p, v)`` to the backward one: its nominal constant acceleration
    (or cruise) plus a correction of the order of the drift. False when that
    correction is not tiny (over 1e-11 of the largest nominal acceleration, or
    velocity, value): the caller then integrates these pieces forwards.
    """
    pe, ve = goal, vf
    for i in range(m - 1, meet, -1):
        d, a, jerk = _piece(breaks, top0, i, jerk_limited)
        vs = ve - d * (a + d * jerk / 2.0)
        ps = pe - d * (vs + d * (a / 2.0 + d * jerk / 6.0))
        rows[i, 0], rows[i, 1], rows[i, 2], rows[i, 3] = ps, vs, a / 2.0, jerk / 6.0
        pe, ve = ps, vs
    d = breaks[meet + 1] - breaks[meet]
    a = top0[meet] if jerk_limited else 0.0
    r1 = ve - v - a * d  # velocity and position still missing at the end of `meet`
    r2 = pe - p - d * (v + d * a / 2.0)
    e3 = (r1 - 2.0 * r2 / d) / (d * d)
    e2 = 3.0 * r2 / (d * d) - r1 / d
    scale = 1.0
    for i in range(m + 1):
        scale = max(scale, abs(top0[i]))
    if not (abs(2.0 * e2) <= 1e-11 * scale and abs(2.0 * e2 + 6.0 * e3 * d) <= 1e-11 * scale):
        return False
    rows[meet, 0], rows[meet, 1], rows[meet, 2], rows[meet, 3] = p, v, a / 2.0 + e2, e3
    return True


@_jit
def _lower_peaks(breaks: FloatArray, top0: FloatArray, nominal: FloatArray, m: int) -> None:
    """Lower the peak at the end of a changing piece that rounding left shorter than nominal.

    With no constant piece to take time from (a triangle of velocity, or of
    acceleration), the piece's rate over its rounded duration would exceed the
    limit by ``ulp(t) / duration``, relative. Moving the peak it rises (or
    falls) to by that fraction keeps the rate at its nominal value and lowers
    the neighbour's too; the motion changes by about ``peak ulp(t)``. Only a
    peak (a value both neighbouring pieces move away from) is moved.
    """
    for i in range(m):
        d = breaks[i + 1] - breaks[i]
        change = top0[i + 1] - top0[i]
        if change == 0.0 or d >= nominal[i]:
            continue
        short = change * (1.0 - d / nominal[i])
        if i + 1 < m and (top0[i + 2] - top0[i + 1]) * change < 0.0:
            top0[i + 1] -= short  # the peak this piece rises to
        elif i > 0 and (top0[i] - top0[i - 1]) * change < 0.0:
            top0[i] += short  # the peak this piece falls from


@_jit
def _drop_empty(breaks: FloatArray, top0: FloatArray, nominal: FloatArray, m: int) -> int:
    """Merge pieces of zero rounded duration into their successor (or predecessor).

    The merged piece keeps the start value of the first and the end value of
    the second, and the sum of their nominal durations.
    """
    i = 0
    while i < m and m > 1:
        if breaks[i + 1] > breaks[i]:
            i += 1
            continue
        if i + 1 < m:  # remove knot i + 1: piece i takes over piece i + 1
            nominal[i] += nominal[i + 1]
            for k in range(i + 1, m):
                breaks[k] = breaks[k + 1]
                nominal[k] = nominal[k + 1]
            for k in range(i + 1, m + 1):
                top0[k] = top0[k + 1]
        else:  # the last piece is empty: the one before it takes its end
            nominal[i - 1] += nominal[i]
            breaks[i] = breaks[i + 1]
            top0[i] = top0[i + 1]
        m -= 1
    return m


@_jit
def _own_pieces(
    start: float,
    goal: float,
    v0: float,
    vf: float,
    phases: FloatArray,
    count: int,
    arrival: float,
    t0: float,
    end: float,
    jerk_limited: bool,
    breaks: FloatArray,
    rows: FloatArray,
    nominal: FloatArray,
    top0: FloatArray,
) -> int:
    """One joint's pieces on the float time grid into ``breaks``/``rows``; returns their number.

    Breakpoints are absolute times, so a piece's duration as the certificate
    sees it, ``breaks[i + 1] - breaks[i]``, is the phase duration rounded to the
    grid of ``t``: off by up to ``ulp(t)``. Integrating the nominal profile over
    rounded durations would leave the highest continuous derivative off by
    ``(its rate) ulp(t)``: the acceleration by ``jerk ulp(t)`` (1e-8 for jerk
    1e4 at t = 5000 s), or without a jerk limit the velocity by ``a ulp(t)``.
    So each piece instead takes that derivative (acceleration with a jerk
    limit, else velocity) from its nominal value at the piece's start exactly
    to the nominal value at its end: the piece's top coefficient (jerk, or
    acceleration) is the difference over the rounded duration. A piece that
    rounding made shorter than nominal is lengthened by whole ulps at the
    expense of its neighbours, passed on until a piece in which that
    derivative is constant (a constant-acceleration or cruise piece) absorbs
    it, so the top coefficient does not exceed its nominal magnitude (unless
    no such piece exists: a profile of changing pieces only). Lower
    derivatives are carried from piece to piece through the returned
    polynomials. Every phase gets a piece, however short (a phase shorter than
    one ulp is lengthened to one by the same rule); only a piece the grid has
    no room for at all is merged into its neighbour.
    """
    m = 0
    if t0 + arrival > t0:  # an arrival below the time resolution at t0 is a hold
        # nominal: the pieces' nominal durations (MAX_PHASES + 1,); top0: the nominal
        # acceleration (or velocity) at their starts (MAX_PHASES + 2,)
        vel = v0  # nominal velocity at the current phase start
        for k in range(count):
            h, acc, jerk = phases[k, 0], phases[k, 1], phases[k, 2]
            nominal[m], top0[m] = h, acc if jerk_limited else vel
            m += 1
            vel += h * (acc + h * jerk / 2.0)
        if m == 0:  # no phase: one piece holding the start state
            nominal[0], top0[0] = arrival, 0.0 if jerk_limited else v0
            m = 1
        top0[m] = 0.0 if jerk_limited else vel  # profiles end at zero acceleration
        breaks[0] = t0
        elapsed = 0.0
        for i in range(1, m):
            elapsed += nominal[i - 1]
            breaks[i] = t0 + elapsed
        tail = end - (t0 + arrival) > 1e-12 * max(1.0, abs(end))
        breaks[m] = t0 + arrival if tail else end
        m = _drop_empty(breaks, top0, nominal, m)  # e.g. a 1e-20 s cruise at t = 9 526 s
        # lengthen short changing pieces by whole ulps: forwards, each taking from the piece
        # after it (which, if it changes too, takes from the one after it, and so on until
        # a constant piece absorbs it); then backwards for the chains that end at the fixed
        # last knot. A constant piece never asks for time.
        for i in range(m - 1):
            for _ in range(16):
                if top0[i + 1] == top0[i] or breaks[i + 1] - breaks[i] >= nominal[i]:
                    break
                later = np.nextafter(breaks[i + 1], np.inf)
                if not later < breaks[i + 2]:
                    break
                breaks[i + 1] = later
        for i in range(m - 1, 0, -1):
            for _ in range(16):
                if top0[i + 1] == top0[i] or breaks[i + 1] - breaks[i] >= nominal[i]:
                    break
                earlier = np.nextafter(breaks[i], -np.inf)
                if not earlier > breaks[i - 1]:
                    break
                breaks[i] = earlier
        _lower_peaks(breaks, top0, nominal, m)  # short pieces with no constant neighbour
        m = _drop_empty(breaks, top0, nominal, m)  # pieces the time grid had no room for
        # the longest constant piece meets the forward and the backward integration
        meet, longest = -1, 0.0
        for i in range(m):
            if top0[i + 1] == top0[i] and breaks[i + 1] - breaks[i] > longest:
                meet, longest = i, breaks[i + 1] - breaks[i]
        first = m if meet < 0 else meet
        p, v = _forward(rows, breaks, top0, 0, first, start, v0, jerk_limited)
        if meet >= 0 and not _meet(rows, breaks, top0, meet, m, p, v, goal, vf, jerk_limited):
            _forward(rows, breaks, top0, meet, m, p, v, jerk_limited)  # no tiny correction
        if tail:  # continue at the reached speed
            h = breaks[m] - breaks[m - 1]
            c = rows[m - 1]
            rows[m, 0] = c[0] + h * (c[1] + h * (c[2] + h * c[3]))
            rows[m, 1] = c[1] + h * (2.0 * c[2] + 3.0 * h * c[3])
            m += 1
    elif end > t0:
        rows[0, 0], rows[0, 1], rows[0, 2], rows[0, 3] = start, v0, 0.0, 0.0
        breaks[0] = t0
        m = 1
    breaks[m] = end
    return m


@_jit
def stack_phases(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    phases: FloatArray,
    counts: NDArray[np.int64],
    arrival: FloatArray,
    t0: float,
) -> tuple[FloatArray, FloatArray]:
    """Common breakpoints (M+1,) and cubic coefficients (M, dof, 4) of all joints' profiles.

    Joint ``q`` runs its phases from ``t0`` until ``t0 + arrival[q]`` and then
    continues at its reached velocity (zero acceleration) until the last
    arrival (pieces by :func:`_own_pieces`). The joints' breakpoints are merged
    (equal times once) and every cubic is re-expanded (Taylor shift) at the
    merged knots.
    """
    dof = start.size
    end = t0 + arrival.max()
    jerk_limited = False
    for q in range(dof):
        for k in range(counts[q]):
            if phases[q, k, 2] != 0.0:
                jerk_limited = True
    own_breaks = np.empty((dof, MAX_PHASES + 2))
    own_rows = np.zeros((dof, MAX_PHASES + 1, 4))
    sizes = np.zeros(dof, dtype=np.int64)  # pieces per joint
    work = np.empty((2, MAX_PHASES + 2))
    for q in range(dof):
        sizes[q] = _own_pieces(
            start[q],
            goal[q],
            v0[q],
            vf[q],
            phases[q],
            counts[q],
            arrival[q],
            t0,
            end,
            jerk_limited,
            own_breaks[q],
            own_rows[q],
            work[0],
            work[1],
        )
    every = np.empty(sizes.sum() + dof)
    n = 0
    for q in range(dof):
        every[n : n + sizes[q] + 1] = own_breaks[q, : sizes[q] + 1]
        n += sizes[q] + 1
    every.sort()
    knots = np.empty(every.size)
    knots[0] = every[0]
    count = 1
    for t in every[1:]:
        if t > knots[count - 1]:
            knots[count] = t
            count += 1
    knots = knots[:count]
    out = np.zeros((count - 1, dof, 4))
    for q in range(dof):
        seg = 0
        for m in range(count - 1):
            # every own knot is a merged knot: the piece starting at or before knots[m]
            # (not the midpoint, which for two adjacent floats is one of them)
            while seg + 1 < sizes[q] and own_breaks[q, seg + 1] <= knots[m]:
                seg += 1
            c = own_rows[q, seg]
            s = knots[m] - own_breaks[q, seg]
            out[m, q, 0] = c[0] + s * (c[1] + s * (c[2] + s * c[3]))
            out[m, q, 1] = c[1] + s * (2.0 * c[2] + 3.0 * s * c[3])
            out[m, q, 2] = c[2] + 3.0 * s * c[3]
            out[m, q, 3] = c[3]
    return knots, out


@_jit
def plan_two_state(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    vmax: FloatArray,
    amax: FloatArray,
    jmax: FloatArray,
    mode: int,
    duration: float,
    t0: float,
) -> tuple[int, int, FloatArray, FloatArray, FloatArray]:
    """:func:`solve_two_state` and, when ``OK``, :func:`stack_phases` in one call.

    Returns ``(status, joint, minimum, breakpoints, coefficients)``; the last two
    are empty unless the status is ``OK``.
    """
    status, joint, minimum, phases, counts = solve_two_state(
        start, goal, v0, vf, vmax, amax, jmax, mode, duration
    )
    if status != OK:
        return status, joint, minimum, np.zeros(0), np.zeros((0, start.size, 4))
    arrival = minimum.copy()
    if mode != NONE:
        arrival[:] = minimum[joint] if mode == SLOWEST else duration
    breaks, coefficients = stack_phases(start, goal, v0, vf, phases, counts, arrival, t0)
    return status, joint, minimum, breaks, coefficients


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels with the types the planner uses."""
    one = np.ones(1)
    for jerk in (math.inf, 1.0):
        for velocity in (0.0, 0.5):
            v = np.full(1, velocity)
            _, _, minimum, phases, counts = solve_two_state(
                np.zeros(1), one, v, v, one, one, np.full(1, jerk), SLOWEST, 0.0
            )
            stack_phases(np.zeros(1), one, v, v, phases, counts, minimum, 0.0)
            for mode in (NONE, SLOWEST, GIVEN):
                plan_two_state(np.zeros(1), one, v, v, one, one, np.full(1, jerk), mode, 10.0, 0.0)
