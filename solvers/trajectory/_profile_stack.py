"""Time-grid stacking of the joints' phases into one piecewise cubic (numba).

Each joint's phases become pieces on the float time grid (absolute
breakpoints, so a piece's duration is its phase's rounded to ``ulp(t)``), the
highest continuous derivative carried exactly from nominal value to nominal
value, integrated forwards from the start and backwards from the goal to
meet in the longest constant piece (:func:`_own_pieces`); then every joint's
knots are merged and each cubic re-expanded at the merged knots
(:func:`stack_states`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_ramps import MAX_PHASES

__all__ = ["stack_states"]

FloatArray = NDArray[np.float64]

_jit = numba.njit(cache=True, error_model="numpy")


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
    a0: float,
    af: float,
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
            nominal[0], top0[0] = arrival, a0 if jerk_limited else v0
            m = 1
        top0[m] = af if jerk_limited else vel  # the goal acceleration, exactly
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
        if tail:  # continue at the reached speed (and goal acceleration)
            h = breaks[m] - breaks[m - 1]
            c = rows[m - 1]
            rows[m, 0] = c[0] + h * (c[1] + h * (c[2] + h * c[3]))
            rows[m, 1] = c[1] + h * (2.0 * c[2] + 3.0 * h * c[3])
            rows[m, 2] = af / 2.0 if jerk_limited else 0.0
            m += 1
    elif end > t0:
        rows[0, 0], rows[0, 1], rows[0, 3] = start, v0, 0.0
        rows[0, 2] = a0 / 2.0 if jerk_limited else 0.0
        breaks[0] = t0
        m = 1
    breaks[m] = end
    return m


@_jit
def stack_states(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    a0: FloatArray,
    af: FloatArray,
    phases: FloatArray,
    counts: NDArray[np.int64],
    arrival: FloatArray,
    t0: float,
    jerk_limited: bool,
) -> tuple[FloatArray, FloatArray]:
    """Common breakpoints (M+1,) and cubic coefficients (M, dof, 4) of all joints' profiles.

    Joint ``q`` runs its phases from ``t0`` until ``t0 + arrival[q]`` and then
    continues at its reached velocity and goal acceleration until the last
    arrival (pieces by :func:`_own_pieces`). The joints' breakpoints are merged
    (equal times once) and every cubic is re-expanded (Taylor shift) at the
    merged knots. ``jerk_limited``: the acceleration is continuous (else the
    velocity is the highest continuous derivative and ``a0``, ``af`` are unused).
    """
    dof = start.size
    end = t0 + arrival.max()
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
            a0[q],
            af[q],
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
