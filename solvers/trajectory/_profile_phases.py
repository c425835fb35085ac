"""Minimum-time and fixed-time phases of one joint between any two states (numba).

:func:`minimum_time_from`: the brake (when the start is outside the limits),
then the fastest member of the families of
:mod:`solvers.trajectory._profile_families` that stays within the velocity
limit (plateaus at ``+-vmax`` first, then every root of every family's
distance residual). :func:`fixed_time_from`: the same start, then the
``CRUISE`` member whose cruise speed makes the total exactly the duration
asked for (the ramps stay as fast as the limits allow, the cruise is slower
and longer). Rest to rest has closed forms.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_families import (
    CRUISE,
    END_ARC,
    EXCESS,
    HOLD_END,
    HOLD_START,
    START_ARC,
    build,
    cruise_time,
    params,
    residual,
    residual_into,
)
from solvers.trajectory._profile_ramps import MAX_PHASES, brake, integrate, push, within_speed
from solvers.trajectory._profile_roots import (
    acceleration_grid,
    brackets,
    brentq,
    brentq_into,
    merged,
    roots,
    speed_grid,
)

__all__ = [
    "GENTLE",
    "MAX_EXTREMAL",
    "extremal_from",
    "fixed_time_from",
    "minimum_time_from",
]

FloatArray = NDArray[np.float64]

_jit = numba.njit(cache=True, error_model="numpy")


@_jit
def _ramp_time(dv: float, a: float, j: float) -> float:
    """Time of the rest-to-rest-acceleration ramp changing the velocity by ``dv``."""
    dv = abs(dv)
    if math.isinf(j):
        return dv / a
    if dv >= a * a / j:
        return dv / a + a / j
    return 2.0 * math.sqrt(dv / j)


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
    residual_ = 2.0 * x**3 / root_j - duration * x * x + distance
    return x * x if abs(residual_) <= 1e-12 * (distance + duration * x * x) else math.nan


@_jit
def _solved(out: FloatArray, vc: float, duration: float, par: FloatArray) -> int:
    """The ``CRUISE`` member through ``vc`` with the cruise that makes the total ``duration``."""
    n = build(out, CRUISE, vc, 0.0, par)
    ramps = out[:n, 0].sum()
    return build(out, CRUISE, vc, max(0.0, duration - ramps), par)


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
        n = push(out, 0, ramp, vc / ramp, 0.0)
        n = push(out, n, duration - 2.0 * ramp, 0.0, 0.0)
        return push(out, n, ramp, -vc / ramp, 0.0)
    half = 0.5 * ramp
    n = push(out, 0, half, 0.0, 4.0 * vc / ramp**2)
    n = push(out, n, half, 2.0 * vc / ramp, -4.0 * vc / ramp**2)
    n = push(out, n, duration - 2.0 * ramp, 0.0, 0.0)
    n = push(out, n, half, 0.0, -4.0 * vc / ramp**2)
    return push(out, n, half, -2.0 * vc / ramp, 4.0 * vc / ramp**2)


@_jit
def _rest_to_rest_fastest(out: FloatArray, distance: float, par: FloatArray) -> int:
    vmax, a, j = par[4], par[5], par[6]
    peak = math.copysign(min(_rest_to_rest_peak(distance, a, j), vmax), distance)
    if peak == 0.0:  # no distance (or one that underflows): no motion
        return 0
    n = build(out, CRUISE, peak, 0.0, par)
    covered, _, _ = integrate(out, 0, n, 0.0, 0.0, 0.0)
    return build(out, CRUISE, peak, max(0.0, (distance - covered) / peak), par)


#: at most this many distinct extremal profiles are kept per joint (Ruckig finds up to 5)
MAX_EXTREMAL = 16


@_jit
def _collect(
    table: FloatArray,
    counts: NDArray[np.int64],
    durations: FloatArray,
    k: int,
    trial: FloatArray,
    n: int,
    par: FloatArray,
) -> int:
    """Insert ``trial`` (sorted by duration) when valid, within the velocity limit and new.

    Two profiles whose durations agree to 1e-12 relative are one (the same
    profile found through two families); returns the new count.
    """
    if n < 0 or k >= MAX_EXTREMAL:
        return k
    covered, _, _ = integrate(trial, 0, n, 0.0, par[0], par[1])
    if abs(covered - par[7]) > 1e-12 * max(1.0, abs(par[7])):
        return k
    if not within_speed(trial, 0, n, par[0], par[4]):
        return k
    total = trial[:n, 0].sum()
    for i in range(k):
        if abs(durations[i] - total) <= 1e-12 * max(1.0, total):
            return k
    pos = k
    while pos > 0 and durations[pos - 1] > total:
        durations[pos] = durations[pos - 1]
        counts[pos] = counts[pos - 1]
        table[pos] = table[pos - 1]
        pos -= 1
    durations[pos] = total
    counts[pos] = n
    table[pos] = 0.0
    table[pos, :n] = trial[:n]
    return k + 1


@_jit
def _extremal(
    table: FloatArray, counts: NDArray[np.int64], durations: FloatArray, par: FloatArray
) -> int:
    """Every distinct valid member of the families that is extremal, fastest first.

    Extremal: at a plateau ``+-vmax``, or at a root of a family's distance
    residual (no cruise). The fastest is the minimum time; as in Ruckig's
    ``Block``, the others bound the blocked intervals of durations (a joint
    that cannot take a duration can take the next extremal one). ``par`` from
    :func:`params`; returns the count.
    """
    v0, a0, vf, af, vmax, j, distance = par[0], par[1], par[2], par[3], par[4], par[6], par[7]
    trial = np.zeros((MAX_PHASES, 3))
    if v0 == 0.0 and vf == 0.0 and a0 == 0.0 and af == 0.0:
        n = _rest_to_rest_fastest(trial, distance, par)
        durations[0], counts[0] = trial[:n, 0].sum(), n
        table[0] = 0.0
        table[0, :n] = trial[:n]
        return 1
    k = 0
    for vc in (vmax, -vmax):
        cruise = cruise_time(vc, par)
        if not math.isnan(cruise):
            n = build(trial, CRUISE, vc, max(cruise, 0.0), par)
            k = _collect(table, counts, durations, k, trial, n, par)
    for vc in roots(CRUISE, speed_grid(par, 8), par):
        n = build(trial, CRUISE, vc, 0.0, par)
        k = _collect(table, counts, durations, k, trial, n, par)
    if not math.isinf(j):
        grid = acceleration_grid(par, 16)
        for kind in (END_ARC, START_ARC):
            for sign in (1.0, -1.0):
                par[9] = sign
                for x in roots(kind, grid, par):
                    n = build(trial, kind, x, 0.0, par)
                    k = _collect(table, counts, durations, k, trial, n, par)
    return k


@_jit
def _fixed(out: FloatArray, duration: float, par: FloatArray) -> int:
    """A ``CRUISE`` member of exactly ``duration`` into ``out``; -1 when none exists."""
    v0, a0, vf, af, vmax = par[0], par[1], par[2], par[3], par[4]
    a, j, distance = par[5], par[6], par[7]
    if v0 == 0.0 and vf == 0.0 and a0 == 0.0 and af == 0.0:
        if distance == 0.0:
            return push(out, 0, duration, 0.0, 0.0)
        peak = math.copysign(min(_rest_to_rest_peak(distance, a, j), vmax), distance)
        at_peak = residual(EXCESS, peak, par)
        if at_peak > 1e-12 * duration:
            return -1
        if at_peak >= 0.0:  # the minimum time itself (to rounding)
            return _solved(out, peak, duration, par)
        vc = _rest_to_rest_cruise(abs(distance), duration, a, j)
        if math.isnan(vc):
            tiny = peak * 1e-12
            at_tiny = residual(EXCESS, tiny, par)
            if not at_tiny > 0.0:
                return -1
            vc = brentq(EXCESS, tiny, peak, at_tiny, at_peak, par)
        gentle = distance / (duration - GENTLE * duration)
        if _ramp_time(vc, a, j) < 0.5 * GENTLE * duration and abs(gentle) < vmax:
            return _gentle(out, distance, duration, j)
        return _solved(out, math.copysign(abs(vc), distance), duration, par)
    slow = np.sort(10.0 ** np.linspace(-9.0, 0.0, 40) * vmax)  # slow cruises, both signs
    speeds = merged(speed_grid(par, 32), -slow[::-1], slow)
    vc = _slowest_root(out, speeds, duration, par)
    if not math.isnan(vc):
        return _solved(out, vc, duration, par)
    if not math.isinf(j):
        n = _held_root(out, duration, par)
        if n >= 0:
            return n
    return _standstill(out, duration, par)


@_jit
def _held_valid(out: FloatArray, n: int, duration: float, par: FloatArray) -> bool:
    """Whether ``out[:n]`` takes ``duration``, reaches the goal state and keeps the speed."""
    if n < 0 or abs(out[:n, 0].sum() - duration) > 1e-12 * max(1.0, duration):
        return False
    p, v, a = integrate(out, 0, n, 0.0, par[0], par[1])
    if abs(p - par[7]) > 1e-12 * max(1.0, abs(par[7])):
        return False
    if abs(v - par[2]) > 1e-12 * max(1.0, abs(par[2])) or abs(a - par[3]) > 1e-12 * par[5]:
        return False
    return within_speed(out, 0, n, par[0], par[4])


@_jit
def _domain_edge(kind: int, good: float, bad: float, par: FloatArray) -> float:
    """The last point from ``good`` towards ``bad`` where ``kind``'s residual is defined."""
    for _ in range(200):
        mid = 0.5 * (good + bad)
        if not min(good, bad) < mid < max(good, bad):
            break
        if math.isnan(residual(kind, mid, par)):
            bad = mid
        else:
            good = mid
    return good


@_jit
def _held_root(out: FloatArray, duration: float, par: FloatArray) -> int:
    """A ``HOLD_END`` / ``HOLD_START`` member of ``duration`` within the limits; -1 when none.

    The durations between a joint's extremal profiles that no ``CRUISE``
    member takes (its cruise would be negative) hold the acceleration at a
    free level instead, as Ruckig's step-2 profiles do. The roots of the
    distance residual in the held acceleration, bracketed on
    :func:`acceleration_grid`; a family's domain ends inside the grid (where
    an arc vanishes: the extreme meets the hold or the other end), so an
    interval with one end outside it is bracketed from the domain's edge,
    found by bisection (and the edge itself is tried: a root can be on it);
    the first valid one.
    """
    grid = acceleration_grid(par, 32)
    scratch = np.empty((MAX_PHASES, 3))
    values = np.empty(grid.size)
    for kind in (HOLD_END, HOLD_START):
        for sign in (1.0, -1.0):
            par[9] = sign
            for i in range(grid.size):
                values[i] = residual_into(scratch, kind, grid[i], par)
            for i in range(grid.size - 1):
                lo, hi, r_lo, r_hi = grid[i], grid[i + 1], values[i], values[i + 1]
                if math.isnan(r_lo) != math.isnan(r_hi):
                    if math.isnan(r_lo):
                        lo = _domain_edge(kind, hi, lo, par)
                        r_lo = residual_into(scratch, kind, lo, par)
                    else:
                        hi = _domain_edge(kind, lo, hi, par)
                        r_hi = residual_into(scratch, kind, hi, par)
                    edge = lo if math.isnan(values[i]) else hi
                    n = build(out, kind, edge, 0.0, par)
                    if _held_valid(out, n, duration, par):
                        return n
                for x in (lo, hi):
                    if residual_into(scratch, kind, x, par) == 0.0:
                        n = build(out, kind, x, 0.0, par)
                        if _held_valid(out, n, duration, par):
                            return n
                if brackets(r_lo, r_hi):
                    x = brentq_into(scratch, kind, lo, hi, r_lo, r_hi, par)
                    n = build(out, kind, x, 0.0, par)
                    if _held_valid(out, n, duration, par):
                        return n
    return -1


@_jit
def _try_root(out: FloatArray, x: float, best: float, duration: float, par: FloatArray) -> float:
    """``x`` when its member of ``duration`` is valid and slower than ``best``, else ``best``."""
    if not math.isnan(best) and abs(x) >= abs(best):
        return best
    n = _solved(out, x, duration, par)
    return x if n >= 0 and within_speed(out, 0, n, par[0], par[4]) else best


@_jit
def _bracketed(
    out: FloatArray,
    scratch: FloatArray,
    speeds: FloatArray,
    values: FloatArray,
    i: int,
    best: float,
    duration: float,
    par: FloatArray,
) -> float:
    """:func:`_try_root` on the root bracketed by ``speeds[i], speeds[i + 1]`` (if any)."""
    lo, hi = values[i], values[i + 1]
    if not brackets(lo, hi):
        return best
    x = brentq_into(scratch, EXCESS, speeds[i], speeds[i + 1], lo, hi, par)
    return _try_root(out, x, best, duration, par)


@_jit
def _slowest_root(out: FloatArray, speeds: FloatArray, duration: float, par: FloatArray) -> float:
    """The root of ``EXCESS`` of least ``|vc|`` whose member of ``duration`` is valid; NaN if none.

    The roots are those bracketed on the sorted, non-zero sample ``speeds``
    (or on it), as :func:`~solvers.trajectory._profile_roots.roots` finds them,
    but the grid is walked outwards from ``vc = 0`` on both sides at once
    (the residual evaluated on demand) and the walk stops as soon as no
    unvisited interval can hold a root slower than the best valid one.
    """
    size = speeds.size
    scratch = np.empty((MAX_PHASES, 3))
    values = np.empty(size)
    seen = np.zeros(size, dtype=np.bool_)
    best = math.nan
    pos = 0
    while pos < size and speeds[pos] < 0.0:
        pos += 1
    neg = pos - 1
    if neg >= 0 and pos < size:  # the interval across zero
        lo = residual_into(scratch, EXCESS, speeds[neg], par)
        hi = residual_into(scratch, EXCESS, speeds[pos], par)
        values[neg], values[pos], seen[neg], seen[pos] = lo, hi, True, True
        best = _bracketed(out, scratch, speeds, values, neg, best, duration, par)
    while neg >= 0 or pos < size:
        up = pos < size and (neg < 0 or speeds[pos] <= -speeds[neg])
        k = pos if up else neg
        if not math.isnan(best) and abs(speeds[k]) >= abs(best):
            break  # every root left is at least as fast
        other = k + 1 if up else k - 1
        for i in (k, other):
            if 0 <= i < size and not seen[i]:
                values[i] = residual_into(scratch, EXCESS, speeds[i], par)
                seen[i] = True
        if values[k] == 0.0:
            best = _try_root(out, speeds[k], best, duration, par)
        if 0 <= other < size:
            best = _bracketed(out, scratch, speeds, values, min(k, other), best, duration, par)
        if up:
            pos += 1
        else:
            neg -= 1
    return best


@_jit
def _standstill(out: FloatArray, duration: float, par: FloatArray) -> int:
    """The ``CRUISE`` member at ``vc = 0`` (a wait at rest) when its ramps cover the distance.

    At rest the cruise covers nothing, so its length is free: when the ramps
    ``(v0, a0) -> (0, 0) -> (vf, af)`` alone cover the distance (e.g. the goal
    at rest exactly at the braking distance) every duration from their time on
    is met by waiting. -1 otherwise.
    """
    n = build(out, CRUISE, 0.0, 0.0, par)
    if n < 0:
        return -1
    covered, _, _ = integrate(out, 0, n, 0.0, par[0], par[1])
    ramps = out[:n, 0].sum()
    if abs(covered - par[7]) > 1e-12 * max(1.0, abs(par[7])) or ramps > duration:
        return -1
    if not within_speed(out, 0, n, par[0], par[4]):
        return -1
    return build(out, CRUISE, 0.0, duration - ramps, par)


@_jit
def _after_brake(
    out: FloatArray, start: float, v0: float, a0: float, vmax: float, amax: float, j: float
) -> tuple[int, float, float, float]:
    """The brake phases into ``out`` and the state ``(p, v, a)`` they reach.

    The acceleration is within its limit then; the velocity is, or is on its
    way back within it (Ruckig's brake may stop at a velocity still above the
    limit, from which full braking would just reach the opposite limit).
    """
    n = brake(out, v0, a0, vmax, amax, j)
    p, v, a = integrate(out, 0, n, start, v0, a0)
    if math.isinf(j):
        return n, p, min(max(v, -vmax), vmax), 0.0
    return n, p, v, min(max(a, -amax), amax)


@_jit
def extremal_from(
    table: FloatArray,
    counts: NDArray[np.int64],
    durations: FloatArray,
    start: float,
    goal: float,
    v0: float,
    a0: float,
    vf: float,
    af: float,
    vmax: float,
    amax: float,
    j: float,
) -> int:
    """The extremal motions ``(start, v0, a0) -> (goal, vf, af)``, fastest first; their count.

    ``table`` (MAX_EXTREMAL, MAX_PHASES, 3), ``counts`` and ``durations``
    (MAX_EXTREMAL,) receive each profile's phases (the brake included), phase
    count and duration [s]. A start outside the limits is braked back within
    them first. The goal state must be within them (the caller checks).
    """
    scratch = np.zeros((MAX_PHASES, 3))
    n, p, v, a = _after_brake(scratch, start, v0, a0, vmax, amax, j)
    par = params(v, a, vf, 0.0 if math.isinf(j) else af, vmax, amax, j, goal - p, 0.0, 1.0)
    motions = np.zeros((MAX_EXTREMAL, MAX_PHASES, 3))
    k = _extremal(motions, counts, durations, par)
    braking = scratch[:n, 0].sum()
    for i in range(k):
        table[i] = 0.0
        table[i, :n] = scratch[:n]
        table[i, n : n + counts[i]] = motions[i, : counts[i]]
        counts[i] += n
        durations[i] += braking
    return k


@_jit
def minimum_time_from(
    out: FloatArray,
    start: float,
    goal: float,
    v0: float,
    a0: float,
    vf: float,
    af: float,
    vmax: float,
    amax: float,
    j: float,
) -> int:
    """Fastest motion ``(start, v0, a0) -> (goal, vf, af)`` into ``out``; the phase count or -1.

    A start outside the limits is braked back within them first. The goal
    state must be within them (the caller checks).
    """
    table = np.zeros((MAX_EXTREMAL, MAX_PHASES, 3))
    counts = np.zeros(MAX_EXTREMAL, dtype=np.int64)
    durations = np.zeros(MAX_EXTREMAL)
    k = extremal_from(table, counts, durations, start, goal, v0, a0, vf, af, vmax, amax, j)
    if k == 0:
        return -1
    out[: counts[0]] = table[0, : counts[0]]
    return int(counts[0])


@_jit
def fixed_time_from(
    out: FloatArray,
    start: float,
    goal: float,
    duration: float,
    v0: float,
    a0: float,
    vf: float,
    af: float,
    vmax: float,
    amax: float,
    j: float,
) -> int:
    """A motion of exactly ``duration`` [s] (brake included) into ``out``; -1 when none exists."""
    n, p, v, a = _after_brake(out, start, v0, a0, vmax, amax, j)
    rest = duration - out[:n, 0].sum()
    if rest < 0.0:
        return -1
    par = params(v, a, vf, 0.0 if math.isinf(j) else af, vmax, amax, j, goal - p, rest, 1.0)
    m = _fixed(out[n:], rest, par)
    return -1 if m < 0 else n + m
