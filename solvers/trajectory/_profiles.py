"""Time-optimal 1-D profiles between two states (zero boundary accelerations).

Every profile is ``ramp(v0 -> vc)``, a cruise at ``vc`` for ``tc >= 0``, and
``ramp(vc -> vf)``. A ramp is the fastest change of velocity from rest
acceleration to rest acceleration:

- acceleration limit ``a`` only: one phase of constant acceleration, ``|dv| / a``;
- with a jerk limit ``j``: jerk ``+j, 0, -j`` (``a`` reached when ``|dv| >= a^2 / j``,
  time ``|dv| / a + a / j``) or ``+j, -j`` (time ``2 sqrt(|dv| / j)``).

Its acceleration is symmetric in time, so it covers ``(v_from + v_to) / 2 * time``.
The seven-phase double-S (and the trapezoid/triangle) is this family; the
minimum time is the best of cruising at ``+-v_max`` and of no cruise at a
root of ``ramp distance(vc) = distance``. A fixed duration ``T`` is met by the
cruise speed ``vc`` at which the family takes exactly ``T``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

__all__ = ["Limits1D", "Profile", "fixed_time_profile", "minimum_time_profile"]

FloatArray = NDArray[np.float64]

#: (duration [s], acceleration at the phase start [unit/s^2], jerk [unit/s^3])
Phase = tuple[float, float, float]


@dataclass(frozen=True)
class Limits1D:
    """Magnitude limits of one joint; ``jerk = inf`` means acceleration-limited only."""

    velocity: float
    acceleration: float
    jerk: float = math.inf

    def ramp_time(self, dv: float) -> float:
        """Fastest time [s] to change velocity by ``|dv|`` from and to zero acceleration."""
        dv = abs(dv)
        a, j = self.acceleration, self.jerk
        if math.isinf(j):
            return dv / a
        if dv >= a * a / j:
            return dv / a + a / j
        return 2.0 * math.sqrt(dv / j)

    def ramp(self, v_from: float, v_to: float) -> list[Phase]:
        """Phases of the fastest velocity change ``v_from -> v_to``."""
        dv = v_to - v_from
        if dv == 0.0:
            return []
        s = math.copysign(1.0, dv)
        a, j = self.acceleration, self.jerk
        if math.isinf(j):
            return [(abs(dv) / a, s * a, 0.0)]
        if abs(dv) >= a * a / j:
            tj = a / j
            return [(tj, 0.0, s * j), (abs(dv) / a - tj, s * a, 0.0), (tj, s * a, -s * j)]
        tj = math.sqrt(abs(dv) / j)
        return [(tj, 0.0, s * j), (tj, s * j * tj, -s * j)]


@dataclass(frozen=True)
class Profile:
    """A 1-D motion of constant-jerk phases from ``start_position``/``start_velocity``."""

    start_position: float
    start_velocity: float
    phases: tuple[Phase, ...]

    @property
    def duration(self) -> float:
        """Total time [s]."""
        return float(sum(p[0] for p in self.phases))

    def pieces(self, start_time: float = 0.0) -> tuple[FloatArray, FloatArray]:
        """Breakpoints (P+1,) and cubic coefficients (P, 4) in local time, ascending powers."""
        total = self.duration
        negligible = 1e-12 * max(1.0, abs(start_time) + total)
        breaks = [start_time]
        rows: list[tuple[float, float, float, float]] = []
        p, v = self.start_position, self.start_velocity
        for h, a, jerk in self.phases:
            if h > negligible:
                rows.append((p, v, a / 2.0, jerk / 6.0))
                breaks.append(breaks[-1] + h)
            p += v * h + a * h * h / 2.0 + jerk * h**3 / 6.0
            v += a * h + jerk * h * h / 2.0
        if not rows:  # every phase negligible: one piece holding the start state
            if total <= 0.0:
                raise ValueError("a profile of zero duration has no pieces")
            rows.append((self.start_position, self.start_velocity, 0.0, 0.0))
            breaks.append(start_time + total)
        breaks[-1] = start_time + total
        return np.asarray(breaks), np.asarray(rows)


def _through(
    limits: Limits1D, p0: float, v0: float, vc: float, cruise: float, vf: float
) -> Profile:
    phases = [*limits.ramp(v0, vc), (cruise, 0.0, 0.0), *limits.ramp(vc, vf)]
    return Profile(p0, v0, tuple(ph for ph in phases if ph[0] > 0.0))


def _ramps(limits: Limits1D, v0: float, vc: float, vf: float) -> tuple[float, float]:
    """(time, distance) of the two ramps through cruise speed ``vc``."""
    t1 = limits.ramp_time(vc - v0)
    t2 = limits.ramp_time(vf - vc)
    return t1 + t2, 0.5 * (v0 + vc) * t1 + 0.5 * (vc + vf) * t2


def _sample_speeds(limits: Limits1D, v0: float, vf: float, count: int) -> FloatArray:
    """Cruise speeds in ``[-v_max, v_max]``, dense where the ramp shape changes."""
    vmax = limits.velocity
    knots = {-vmax, vmax, v0, vf, 0.0}
    if not math.isinf(limits.jerk):
        w = limits.acceleration**2 / limits.jerk
        knots |= {v0 - w, v0 + w, vf - w, vf + w}
    edges = np.unique(np.clip(np.fromiter(knots, float), -vmax, vmax))
    grid = [np.linspace(lo, hi, count + 2) for lo, hi in itertools.pairwise(edges)]
    return np.unique(np.concatenate(grid))


def _roots(fn: Callable[[float], float], speeds: FloatArray) -> list[float]:
    """Roots of ``fn`` bracketed on the sample grid ``speeds`` (NaN = outside the domain)."""
    values = np.array([fn(float(v)) for v in speeds])
    out: list[float] = []
    for k in range(speeds.size):
        if values[k] == 0.0:
            out.append(float(speeds[k]))
    for k in range(speeds.size - 1):
        lo, hi = values[k], values[k + 1]
        if (
            np.isfinite(lo)
            and np.isfinite(hi)
            and lo != 0.0
            and hi != 0.0
            and (lo < 0.0) != (hi < 0.0)
        ):
            out.append(float(brentq(fn, speeds[k], speeds[k + 1], xtol=1e-15, rtol=1e-15)))
    return out


def _rest_to_rest_peak(limits: Limits1D, distance: float) -> float:
    """Peak speed [unit/s] of the no-cruise rest-to-rest profile over ``|distance|``."""
    d = abs(distance)
    a, j = limits.acceleration, limits.jerk
    if math.isinf(j):
        return math.sqrt(d * a)
    if d >= 2.0 * a**3 / j**2:
        return 0.5 * a * (-a / j + math.sqrt((a / j) ** 2 + 4.0 * d / a))
    return float((d * d * j / 4.0) ** (1.0 / 3.0))


def _rest_to_rest_cruise(limits: Limits1D, distance: float, duration: float) -> float | None:
    """Cruise speed of the rest-to-rest profile of exactly ``duration`` (closed forms).

    ``duration = ramp_time(vc) + distance / vc``; the smaller root keeps the
    cruise non-negative. None when the closed forms do not apply (the caller
    then brackets the root numerically).
    """
    a, j = limits.acceleration, limits.jerk
    if math.isinf(j):
        disc = (a * duration) ** 2 - 4.0 * a * distance
        return None if disc < 0.0 else 0.5 * (a * duration - math.sqrt(disc))
    lead = duration - a / j  # vc^2 / a - lead vc + distance = 0 when vc >= a^2 / j
    disc = lead * lead - 4.0 * distance / a
    if disc >= 0.0 and lead > 0.0:
        vc = 0.5 * a * (lead - math.sqrt(disc))
        if vc >= a * a / j:
            return vc
    # vc < a^2 / j: g(x) = 2 x^3 / sqrt(j) - duration x^2 + distance = 0 with x = sqrt(vc);
    # g(x) = x^2 (T(vc) - duration) is concave and decreasing left of the fastest
    # peak, so Newton steps from x0 (where g <= 0) decrease monotonically to the root
    root_j = math.sqrt(j)
    x = min(math.sqrt(_rest_to_rest_peak(limits, distance)), a / root_j)
    for _ in range(60):
        g = 2.0 * x**3 / root_j - duration * x * x + distance
        slope = 6.0 * x * x / root_j - 2.0 * duration * x
        if slope >= 0.0 or x <= 0.0:
            return None
        step = g / slope
        x -= step
        if abs(step) <= 1e-13 * x:
            break
    residual = 2.0 * x**3 / root_j - duration * x * x + distance
    return x * x if abs(residual) <= 1e-12 * (distance + duration * x * x) else None


def minimum_time_profile(
    limits: Limits1D, start: float, goal: float, v0: float = 0.0, vf: float = 0.0
) -> Profile:
    """Fastest motion ``(start, v0) -> (goal, vf)`` within ``limits`` (zero end accelerations).

    ``|v0|`` and ``|vf|`` must not exceed ``limits.velocity`` (the caller checks).
    """
    distance = goal - start
    vmax = limits.velocity
    candidates: list[tuple[float, float, float]] = []  # (time, vc, cruise)
    if v0 == 0.0 and vf == 0.0:
        peak = math.copysign(min(_rest_to_rest_peak(limits, distance), vmax), distance)
        if peak == 0.0:  # no distance (or one that underflows): no motion
            return Profile(start, 0.0, ())
        ramp_time, ramp_distance = _ramps(limits, 0.0, peak, 0.0)
        cruise = max(0.0, (distance - ramp_distance) / peak)
        return _through(limits, start, 0.0, peak, cruise, 0.0)
    for vc in (vmax, -vmax):
        ramp_time, ramp_distance = _ramps(limits, v0, vc, vf)
        cruise = (distance - ramp_distance) / vc
        if cruise >= 0.0:
            candidates.append((ramp_time + cruise, vc, cruise))
    speeds = _sample_speeds(limits, v0, vf, 8)
    for vc in _roots(lambda v: _ramps(limits, v0, v, vf)[1] - distance, speeds):
        candidates.append((_ramps(limits, v0, vc, vf)[0], vc, 0.0))
    best = min(candidates)
    return _through(limits, start, v0, best[1], best[2], vf)


def fixed_time_profile(
    limits: Limits1D,
    start: float,
    goal: float,
    duration: float,
    v0: float = 0.0,
    vf: float = 0.0,
) -> Profile | None:
    """A motion of exactly ``duration`` [s] in the same family, or None when none exists.

    The cruise speed is re-solved (not a uniform slow-down): the ramps stay as
    fast as the limits allow and the cruise is slower and longer.
    """
    distance = goal - start
    if v0 == 0.0 and vf == 0.0 and distance == 0.0:
        return Profile(start, 0.0, ((duration, 0.0, 0.0),))

    def excess(vc: float) -> float:
        if vc == 0.0:
            return math.nan
        ramp_time, ramp_distance = _ramps(limits, v0, vc, vf)
        cruise = (distance - ramp_distance) / vc
        return ramp_time + cruise - duration if cruise >= -1e-12 * duration else math.nan

    if v0 == 0.0 and vf == 0.0:
        peak = math.copysign(min(_rest_to_rest_peak(limits, distance), limits.velocity), distance)
        at_peak = excess(peak)
        if at_peak > 1e-12 * duration:
            return None
        if at_peak >= 0.0:  # the minimum time itself (to rounding)
            return _solved(limits, start, v0, peak, vf, duration)
        vc = _rest_to_rest_cruise(limits, abs(distance), duration)
        if vc is None:
            tiny = peak * 1e-12
            if not excess(tiny) > 0.0:
                return None
            vc = float(brentq(excess, tiny, peak, xtol=1e-15, rtol=1e-15))
        return _solved(limits, start, v0, math.copysign(vc, distance), vf, duration)
    speeds = _sample_speeds(limits, v0, vf, 64)
    speeds = np.unique(np.concatenate([speeds, np.geomspace(1e-9, 1.0, 40) * limits.velocity]))
    speeds = np.unique(np.concatenate([speeds, -speeds]))
    roots = _roots(excess, speeds[speeds != 0.0])
    if not roots:
        return None
    vc = min(roots, key=abs)
    return _solved(limits, start, v0, vc, vf, duration)


def _solved(
    limits: Limits1D, start: float, v0: float, vc: float, vf: float, duration: float
) -> Profile:
    """The profile through ``vc`` with the cruise set so that the total is ``duration``."""
    ramp_time, _ = _ramps(limits, v0, vc, vf)
    return _through(limits, start, v0, vc, max(0.0, duration - ramp_time), vf)
