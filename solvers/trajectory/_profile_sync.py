"""Synchronization of the joints' profiles (numba): own minimum, slowest joint, given duration.

``NONE``: each joint at its own minimum time; ``SLOWEST``: every joint
re-solved (:func:`solvers.trajectory._profile_phases.fixed_time_from`) to
arrive at the slowest joint's minimum; ``GIVEN``: at a given duration.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.trajectory._profile_phases import fixed_time_from, minimum_time_from
from solvers.trajectory._profile_ramps import MAX_PHASES

__all__ = [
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
NONE, SLOWEST, GIVEN = 0, 1, 2
#: statuses of :func:`solve_states`
OK, BLOCKED, TOO_SHORT, NO_MOTION, NO_PROFILE = 0, 1, 2, 3, 4

_jit = numba.njit(cache=True, error_model="numpy")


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
) -> tuple[int, int, FloatArray, FloatArray, NDArray[np.int64]]:
    """Every joint's profile: ``(status, joint, minimum (dof,), phases (dof, 9, 3), counts)``.

    ``joint`` is the joint a non-``OK`` status is about (else the slowest).
    ``NO_PROFILE``: no profile of the families reaches ``joint``'s goal state.
    """
    dof = start.size
    phases = np.zeros((dof, MAX_PHASES, 3))
    counts = np.zeros(dof, dtype=np.int64)
    minimum = np.zeros(dof)
    for q in range(dof):
        counts[q] = minimum_time_from(
            phases[q], start[q], goal[q], v0[q], a0[q], vf[q], af[q], vmax[q], amax[q], jmax[q]
        )
        if counts[q] < 0:
            return NO_PROFILE, q, minimum, phases, counts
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
        if minimum[q] >= duration * (1.0 - 1e-12):  # its own minimum, to rounding (ties)
            continue
        counts[q] = fixed_time_from(
            phases[q],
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
        if counts[q] < 0:
            return BLOCKED, q, minimum, phases, counts
    return OK, slowest, minimum, phases, counts
