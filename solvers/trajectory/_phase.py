"""``sync = "phase"``: every joint on one straight line in joint space.

When the displacement and every boundary velocity and acceleration are
parallel (one direction ``u``, ``|u| = 1``), the motion is ``q(t) = q_0 + u s(t)``
with ``s`` a time-optimal 1-D profile from ``0`` to ``L = |goal - start|``
under the limits the line allows: ``min_j limit_j / |u_j|`` for each of
velocity, acceleration and jerk. Every joint then runs a scaled copy of the
same phases (Ruckig's phase synchronization does the same with the limiting
joint's profile). When the states are not parallel there is no straight-line
motion between them: the caller falls back to time synchronization.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from solvers.trajectory import _profile_kernel as kernel

if TYPE_CHECKING:
    from solvers.trajectory.time_optimal import JointLimits, State

__all__ = ["line_move"]

FloatArray = NDArray[np.float64]

#: relative tolerance of "parallel": the part of a vector off the line, over its length
PARALLEL = 1e-12


def _direction(start: State, goal: State) -> tuple[FloatArray, float] | str:
    """The unit direction and the length of the line, or why there is none."""
    delta = goal.position - start.position
    length = float(np.linalg.norm(delta))
    vectors = {
        "velocities[0]": start.velocity,
        "accelerations[0]": start.acceleration,
        "velocities[1]": goal.velocity,
        "accelerations[1]": goal.acceleration,
    }
    if length > 0.0:
        u = delta / length
    else:
        moving = [v for v in vectors.values() if np.linalg.norm(v) > 0.0]
        if not moving:
            return "start equals goal, there is no line to move along"
        u = moving[0] / np.linalg.norm(moving[0])
    for name, vector in vectors.items():
        off = vector - float(vector @ u) * u
        if np.linalg.norm(off) > PARALLEL * max(1.0, float(np.linalg.norm(vector))):
            return f"{name} is not parallel to the displacement (no straight-line motion)"
    return u, length


def line_move(
    start: State,
    goal: State,
    limits: JointLimits,
    given: tuple[float, float] | None,
    t0: float,
) -> tuple[FloatArray, FloatArray, float] | str:
    """``(breakpoints, coefficients, duration)`` of the straight-line motion, or why not."""
    found = _direction(start, goal)
    if isinstance(found, str):
        return found
    u, length = found
    moving = np.abs(u) > 0.0
    scale = np.abs(u[moving])
    vmax, amax, jmax = (
        np.array([float(np.min(bound[moving] / scale))])
        for bound in (limits.velocity, limits.acceleration, limits.jerk)
    )
    along = [np.array([float(x @ u)]) for x in (start.velocity, goal.velocity)]
    accel = [np.array([float(x @ u)]) for x in (start.acceleration, goal.acceleration)]
    mode, duration = (kernel.SLOWEST, 0.0) if given is None else (kernel.GIVEN, given[1])
    status, _, total, minimum, phases, counts = kernel.solve_states(
        np.zeros(1),
        np.array([length]),
        along[0],
        along[1],
        accel[0],
        accel[1],
        vmax,
        amax,
        jmax,
        mode,
        duration,
    )
    if status == kernel.TOO_SHORT:
        return f"the line needs at least {minimum[0]:.9g} s"
    if status != kernel.OK:
        return "no profile along the line meets the request"
    dof = u.size
    joint_phases = np.repeat(phases, dof, axis=0)
    joint_phases[:, :, 1:] *= u[:, None, None]
    breaks, coefficients = kernel.stack_states(
        start.position,
        goal.position,
        start.velocity,
        goal.velocity,
        start.acceleration,
        goal.acceleration,
        joint_phases,
        np.repeat(counts, dof),
        np.full(dof, total),
        t0,
        bool(np.isfinite(limits.jerk[0])),
    )
    return breaks, coefficients, total
