"""Compiled time-optimal 1-D profiles between two states, for all joints in one call (numba).

The maths is cut along its seams, one module each:

- :mod:`~solvers.trajectory._profile_ramps`: phases, arcs, ramps and the brake
  that brings a start outside the limits back within them;
- :mod:`~solvers.trajectory._profile_families`: the one-parameter families every
  time-optimal profile belongs to, and their residuals;
- :mod:`~solvers.trajectory._profile_roots`: sample grids and Brent's method;
- :mod:`~solvers.trajectory._profile_phases`: one joint's minimum-time and
  fixed-time phases;
- :mod:`~solvers.trajectory._profile_sync`: the joints synchronized;
- :mod:`~solvers.trajectory._profile_stack`: the joints' phases stacked on the
  float time grid as one piecewise cubic.

This module is their face (the names the planners use) and holds the fused
plan call and the warm-up. A profile is at most ``MAX_PHASES`` phases
``(duration, acceleration at its start, jerk)``; ``jerk = inf`` means
acceleration-limited only (boundary accelerations then unused).

Status codes of :func:`solve_two_state`: ``OK``; ``BLOCKED`` (``joint`` cannot
arrive exactly at the common duration); ``TOO_SHORT`` (a given duration is
below ``joint``'s minimum); ``NO_MOTION`` (every joint's minimum is below 1e-9 s
and no duration was given); ``NO_PROFILE`` (no profile reaches ``joint``'s goal).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_phases import fixed_time_from, minimum_time_from
from solvers.trajectory._profile_ramps import MAX_PHASES, brake, peak_speed
from solvers.trajectory._profile_stack import stack_states
from solvers.trajectory._profile_sync import (
    AT_LEAST,
    BLOCKED,
    GIVEN,
    NO_MOTION,
    NO_PROFILE,
    NONE,
    OK,
    SLOWEST,
    TOO_SHORT,
    solve_states,
)

__all__ = [
    "AT_LEAST",
    "BLOCKED",
    "GIVEN",
    "MAX_PHASES",
    "NONE",
    "NO_MOTION",
    "NO_PROFILE",
    "OK",
    "SLOWEST",
    "TOO_SHORT",
    "fixed_time_phases",
    "goal_over",
    "minimum_time_phases",
    "plan_states",
    "plan_two_state",
    "promise_columns",
    "solve_states",
    "solve_two_state",
    "stack_phases",
    "stack_states",
    "warm_up",
]

FloatArray = NDArray[np.float64]

_jit = numba.njit(cache=True, error_model="numpy")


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
    """Fastest motion ``(start, v0) -> (goal, vf)`` at zero end accelerations; the phase count."""
    return minimum_time_from(out, start, goal, v0, 0.0, vf, 0.0, vmax, a, j)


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
    """A motion of exactly ``duration`` at zero end accelerations; -1 when none exists."""
    return fixed_time_from(out, start, goal, duration, v0, 0.0, vf, 0.0, vmax, a, j)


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
) -> tuple[int, int, float, FloatArray, FloatArray, NDArray[np.int64]]:
    """:func:`solve_states` at zero end accelerations."""
    zero = np.zeros(start.size)
    return solve_states(start, goal, v0, vf, zero, zero, vmax, amax, jmax, mode, duration)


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
    """:func:`stack_states` at zero end accelerations (jerk-limited when any phase has jerk)."""
    jerk_limited = False
    for q in range(start.size):
        for k in range(counts[q]):
            if phases[q, k, 2] != 0.0:
                jerk_limited = True
    zero = np.zeros(start.size)
    return stack_states(start, goal, v0, vf, zero, zero, phases, counts, arrival, t0, jerk_limited)


@_jit
def plan_states(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    a0: FloatArray,
    af: FloatArray,
    vmax: FloatArray,
    amax: FloatArray,
    jmax: FloatArray,
    mode: int,
    duration: float,
    t0: float,
) -> tuple[int, int, FloatArray, FloatArray, FloatArray]:
    """:func:`solve_states` and, when ``OK``, :func:`stack_states` in one call.

    Returns ``(status, joint, minimum, breakpoints, coefficients)``; the last two
    are empty unless the status is ``OK``.
    """
    status, joint, common, minimum, phases, counts = solve_states(
        start, goal, v0, vf, a0, af, vmax, amax, jmax, mode, duration
    )
    if status != OK:
        return status, joint, minimum, np.zeros(0), np.zeros((0, start.size, 4))
    arrival = minimum.copy()
    if mode != NONE:
        arrival[:] = common
    jerk_limited = not math.isinf(jmax[0])
    breaks, coefficients = stack_states(
        start, goal, v0, vf, a0, af, phases, counts, arrival, t0, jerk_limited
    )
    return status, joint, minimum, breaks, coefficients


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
    """:func:`plan_states` at zero end accelerations."""
    zero = np.zeros(start.size)
    return plan_states(start, goal, v0, vf, zero, zero, vmax, amax, jmax, mode, duration, t0)


@_jit
def goal_over(
    vf: FloatArray, af: FloatArray, vmax: FloatArray, amax: FloatArray, jmax: FloatArray
) -> tuple[int, int]:
    """The first goal value beyond its limit (1e-12 relative): ``(kind, joint)``, else (-1, -1).

    Kinds: 0 the velocity, 1 the acceleration, 2 the velocity before the last jerk
    arc ``v - a |a| / (2 jerk)`` (beyond ``vmax``: only reachable through it).
    In that order of kinds, then joints (NaN is never beyond).
    """
    slack = 1.0 + 1e-12
    for kind in range(3):
        for q in range(vf.size):
            if kind == 0:
                over = abs(vf[q]) > vmax[q] * slack
            elif kind == 1:
                over = abs(af[q]) > amax[q] * slack
            else:
                coming = vf[q] - af[q] * abs(af[q]) / (2.0 * jmax[q])
                over = abs(coming) > vmax[q] * slack
            if over:
                return kind, q
    return -1, -1


@_jit
def promise_columns(
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    a0: FloatArray,
    af: FloatArray,
    vmax: FloatArray,
    amax: FloatArray,
    jmax: FloatArray,
    arrival: FloatArray,
    t0: float,
    orders: int,
) -> tuple[
    FloatArray, NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray, FloatArray
]:
    """A two-state motion's boundary promises as columns, and the limits to promise.

    Columns ``(times, joints, orders, values)``, joint by joint, for each order
    ``d < orders`` the start at ``t0`` and the goal at ``t0 + arrival``, all
    copied from the request. Then the velocity and acceleration bounds: the
    limits, except for a joint whose start needs a brake (outside its limits or
    heading out of them), whose bound is the largest of the limit, its start
    and the brake's own peak (velocity, times ``1 + 1e-12``) and of the limit
    and its start (acceleration); such a joint is one where a bound differs
    from its limit, or the brake's phase count is non-zero (``braked``, 0/1).
    """
    dof = start.size
    size = 2 * orders * dof
    times = np.empty(size)
    joints = np.empty(size, dtype=np.int64)
    derivs = np.empty(size, dtype=np.int64)
    values = np.empty(size)
    i = 0
    for q in range(dof):
        for d in range(orders):
            first = start[q] if d == 0 else (v0[q] if d == 1 else a0[q])
            last = goal[q] if d == 0 else (vf[q] if d == 1 else af[q])
            times[i], joints[i], derivs[i], values[i] = t0, q, d, first
            times[i + 1], joints[i + 1], derivs[i + 1] = t0 + arrival[q], q, d
            values[i + 1] = last
            i += 2
    vbound = vmax.copy()
    abound = amax.copy()
    braked = np.zeros(dof)
    table = np.zeros((MAX_PHASES, 3))
    for q in range(dof):
        count = brake(table, v0[q], a0[q], vmax[q], amax[q], jmax[q])
        if count == 0:
            continue
        braked[q] = 1.0
        peak = max(abs(v0[q]), peak_speed(table, 0, count, v0[q]))
        vbound[q] = max(vmax[q], peak * (1.0 + 1e-12))
        abound[q] = max(amax[q], abs(a0[q]))
    return times, joints, derivs, values, vbound, abound, braked


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernels with the types the planner uses."""
    one = np.ones(1)
    for jerk in (math.inf, 1.0):
        for velocity in (0.0, 0.5):
            v = np.full(1, velocity)
            _, _, _, minimum, phases, counts = solve_two_state(
                np.zeros(1), one, v, v, one, one, np.full(1, jerk), SLOWEST, 0.0
            )
            stack_phases(np.zeros(1), one, v, v, phases, counts, minimum, 0.0)
            for mode in (NONE, SLOWEST, GIVEN, AT_LEAST):
                plan_two_state(np.zeros(1), one, v, v, one, one, np.full(1, jerk), mode, 10.0, 0.0)
                plan_states(
                    np.zeros(1), one, v, v, v, v, one, one, np.full(1, jerk), mode, 10.0, 0.0
                )
            goal_over(v, v, one, one, np.full(1, jerk))
            # called from Python too: the time sync's search for a common duration and
            # the phase sync's line (compiled inside the calls above, they would
            # otherwise compile again at their first call of a process)
            _, _, _, minimum, phases, counts = solve_states(
                np.zeros(1), one, v, v, v, v, one, one, np.full(1, jerk), SLOWEST, 0.0
            )
            stack_states(
                np.zeros(1), one, v, v, v, v, phases, counts, minimum, 0.0, jerk < math.inf
            )
            promise_columns(np.zeros(1), one, v, v, v, v, one, one, np.full(1, jerk), one, 0.0, 3)
