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
from solvers.trajectory._profile_ramps import MAX_PHASES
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
    "minimum_time_phases",
    "plan_states",
    "plan_two_state",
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
