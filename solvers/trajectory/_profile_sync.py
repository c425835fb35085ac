"""Synchronization of the joints' profiles (numba): own minimum, common duration, given duration.

``NONE``: each joint at its own minimum time. ``SLOWEST``: every joint
arrives together at the earliest duration all can take (Ruckig's
synchronization): the slowest joint's minimum, or, when a joint cannot take
it (it falls in a blocked interval of that joint's durations, between two
of its extremal profiles), that joint's next extremal duration, which ends
the interval, and again until every joint takes the duration. ``AT_LEAST``:
the same search from a given duration up. ``GIVEN``: exactly a given
duration. A joint whose extremal profile has the common duration takes it;
the others are re-solved
(:func:`solvers.trajectory._profile_phases.fixed_time_from`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_phases import MAX_EXTREMAL, extremal_from, fixed_time_from
from solvers.trajectory._profile_ramps import MAX_PHASES

__all__ = [
    "AT_LEAST",
    "BLOCKED",
    "GIVEN",
    "NONE",
    "NO_MOTION",
    "NO_PROFILE",
    "OK",
    "SLOWEST",
    "TOO_SHORT",
    "solve_states",
]

FloatArray = NDArray[np.float64]

#: modes of :func:`solve_states`
NONE, SLOWEST, GIVEN, AT_LEAST = 0, 1, 2, 3
#: statuses of :func:`solve_states`
OK, BLOCKED, TOO_SHORT, NO_MOTION, NO_PROFILE = 0, 1, 2, 3, 4

_jit = numba.njit(cache=True, error_model="numpy")


@_jit
def _at_duration(
    out: FloatArray,
    table: FloatArray,
    found_counts: NDArray[np.int64],
    durations: FloatArray,
    found: int,
    duration: float,
    q: int,
    start: FloatArray,
    goal: FloatArray,
    v0: FloatArray,
    vf: FloatArray,
    a0: FloatArray,
    af: FloatArray,
    vmax: FloatArray,
    amax: FloatArray,
    jmax: FloatArray,
) -> int:
    """Joint ``q``'s phases of exactly ``duration`` into ``out`` (extremal or re-solved); or -1."""
    same = -1
    for i in range(found):  # an extremal profile of this duration (to rounding)
        if abs(durations[i] - duration) <= 1e-12 * max(1.0, duration):
            same = i
            break
    if same < 0 and durations[0] >= duration * (1.0 - 1e-12):
        same = 0  # its own minimum, to rounding (ties)
    if same >= 0:
        out[:] = table[same]
        return int(found_counts[same])
    return fixed_time_from(
        out,
        start[q],
        goal[q],
        duration,
        v0[q],
        a0[q],
        vf[q],
        af[q],
        vmax[q],
        amax[q],
        jmax[q],
    )


@_jit
def solve_states(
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
) -> tuple[int, int, float, FloatArray, FloatArray, NDArray[np.int64]]:
    """Every joint's profile: ``(status, joint, duration, minimum, phases, counts)``.

    ``minimum`` (dof,), ``phases`` (dof, 9, 3), ``counts`` (dof,).

    ``joint`` is the joint a non-``OK`` status is about (else the slowest);
    ``duration`` [s] is the common one (``SLOWEST``, ``AT_LEAST``, ``GIVEN``;
    the slowest minimum for ``NONE``). ``NO_PROFILE``: no profile of the
    families reaches ``joint``'s goal state.
    """
    dof = start.size
    phases = np.zeros((dof, MAX_PHASES, 3))
    counts = np.zeros(dof, dtype=np.int64)
    minimum = np.zeros(dof)
    tables = np.zeros((dof, MAX_EXTREMAL, MAX_PHASES, 3))
    found_counts = np.zeros((dof, MAX_EXTREMAL), dtype=np.int64)
    durations = np.zeros((dof, MAX_EXTREMAL))
    found = np.zeros(dof, dtype=np.int64)
    for q in range(dof):
        found[q] = extremal_from(
            tables[q],
            found_counts[q],
            durations[q],
            start[q],
            goal[q],
            v0[q],
            a0[q],
            vf[q],
            af[q],
            vmax[q],
            amax[q],
            jmax[q],
        )
        if found[q] == 0:
            return NO_PROFILE, q, duration, minimum, phases, counts
        minimum[q] = durations[q, 0]
        counts[q] = found_counts[q, 0]
        phases[q] = tables[q, 0]
    slowest = int(np.argmax(minimum))
    if mode == NONE:
        return OK, slowest, minimum[slowest], minimum, phases, counts
    if mode == GIVEN and duration < minimum[slowest] * (1.0 - 1e-12):
        return TOO_SHORT, slowest, duration, minimum, phases, counts
    if mode in (SLOWEST, AT_LEAST):
        if mode == SLOWEST and minimum[slowest] < 1e-9:
            return NO_MOTION, slowest, minimum[slowest], minimum, phases, counts
        duration = max(duration, minimum[slowest])
    q = 0
    while q < dof:
        counts[q] = _at_duration(
            phases[q],
            tables[q],
            found_counts[q],
            durations[q],
            found[q],
            duration,
            q,
            start,
            goal,
            v0,
            vf,
            a0,
            af,
            vmax,
            amax,
            jmax,
        )
        if counts[q] >= 0:
            q += 1
            continue
        later = duration
        if mode != GIVEN:  # the end of the blocked interval: this joint's next extremal profile
            for i in range(found[q]):
                if durations[q, i] > duration * (1.0 + 1e-12):
                    later = durations[q, i]
                    break
        if later == duration:
            return BLOCKED, q, duration, minimum, phases, counts
        duration, q = later, 0  # every joint again at the later duration
    return OK, slowest, duration, minimum, phases, counts
