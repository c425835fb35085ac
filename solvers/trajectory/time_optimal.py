"""``method = "time_optimal"``: the fastest motion the joint limits allow.

Between two states (two waypoints) every joint gets a time-optimal 1-D profile
(:mod:`solvers.trajectory._profiles`): trapezoid/triangle under velocity and
acceleration limits, the seven-phase double-S when ``limits.jerk`` is given.
``sync = "time"``: every joint arrives at the slowest joint's minimum time, the
others re-solved for that duration; ``sync = "none"``: each joint arrives at its
own minimum time and then continues at its goal velocity (a constant hold for a
goal at rest), so that all coordinates share ``[t_0, t_M]``.

Through three or more waypoints: :mod:`solvers.trajectory._path_timing`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import BoundaryCondition, Promises
from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import _profile_kernel as kernel
from solvers.trajectory._path_timing import time_optimal_path
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._profiles import Limits1D
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["JointLimits", "time_optimal_from_spec", "time_optimal_two_state"]

FloatArray = NDArray[np.float64]


def _joint_limits(spec: TrajectorySpec) -> JointLimits:
    if spec.max_velocity is None or spec.max_acceleration is None:
        missing = "velocity" if spec.max_velocity is None else "acceleration"
        raise InvalidInput(
            f"method 'time_optimal' needs limits.velocity and limits.acceleration; "
            f"limits.{missing} is missing",
            loc=("limits", missing),
        )
    jerk = spec.max_jerk if spec.max_jerk is not None else np.full(spec.dof, math.inf)
    return JointLimits(
        np.ascontiguousarray(spec.max_velocity, dtype=float),
        np.ascontiguousarray(spec.max_acceleration, dtype=float),
        np.ascontiguousarray(jerk, dtype=float),
    )


def _end_values(spec: TrajectorySpec, name: str, values: FloatArray | None) -> FloatArray:
    n, dof = spec.waypoints.shape
    out = np.zeros((n, dof)) if values is None else np.nan_to_num(values, nan=0.0)
    if n > 2 and np.any(out[1:-1] != 0.0):
        i, j = np.argwhere(out[1:-1] != 0.0)[0]
        raise InvalidInput(
            f"{name}[{i + 1}][{j}] = {out[i + 1, j]:g}: time_optimal through waypoints "
            f"computes the via {name} itself; leave them null",
            loc=(name, int(i) + 1, int(j)),
        )
    return out


def time_optimal_from_spec(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``time_optimal`` request (two states or a path through waypoints)."""
    limits = _joint_limits(spec)
    velocities = _end_values(spec, "velocities", spec.velocities)
    accelerations = _end_values(spec, "accelerations", spec.accelerations)
    if np.any(accelerations != 0.0):
        i, j = np.argwhere(accelerations != 0.0)[0]
        raise InvalidInput(
            f"accelerations[{i}][{j}] = {accelerations[i, j]:g}: time_optimal starts and ends "
            "at zero acceleration",
            loc=("accelerations", int(i), int(j)),
        )
    given = None
    if spec.times is not None or spec.durations is not None:
        times = spec.absolute_times()
        given = (float(times[0]), float(times[-1] - times[0]))
    if spec.waypoints.shape[0] > 2:
        if np.any(velocities != 0.0):
            i, j = np.argwhere(velocities != 0.0)[0]
            raise InvalidInput(
                f"velocities[{i}][{j}] = {velocities[i, j]:g}: time_optimal through waypoints "
                "starts and ends at rest",
                loc=("velocities", int(i), int(j)),
            )
        result = time_optimal_path(spec.waypoints, limits.per_joint(), given=given)
        if given is not None and spec.waypoints.shape[0] > 2:
            result.notes.append(
                "times/durations: only the total duration is used; the via times follow from "
                "the path timing"
            )
        return result
    ends = np.ascontiguousarray(spec.waypoints, dtype=float)
    return time_optimal_two_state(
        ends[0], ends[1], velocities[0], velocities[1], limits, spec.sync, given
    )


def _check_velocity(name: str, row: int, values: FloatArray, vmax: FloatArray) -> None:
    over = np.abs(values) > vmax
    if over.any():
        j = int(np.argmax(over))
        what = "goal" if row else "start"
        raise Infeasible(
            f"joint {j}: the {what} velocity {name}[{row}][{j}] = {values[j]:g} cannot be "
            f"reached within limits.velocity[{j}] = {vmax[j]:g}",
            loc=(name, row, j),
            extras={"joint": j, "velocity": float(values[j]), "limit": float(vmax[j])},
        )


@dataclass(frozen=True)
class JointLimits:
    """Per-joint magnitude limits (dof,); ``jerk = inf``: acceleration-limited only."""

    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray

    @property
    def jerk_limited(self) -> bool:
        """Whether the profiles are double-S (a finite jerk limit on the first joint)."""
        return bool(np.isfinite(self.jerk[0]))

    def per_joint(self) -> list[Limits1D]:
        """The same limits as one :class:`Limits1D` per joint."""
        return [
            Limits1D(float(v), float(a), float(j))
            for v, a, j in zip(self.velocity, self.acceleration, self.jerk, strict=True)
        ]


def time_optimal_two_state(
    start: FloatArray,
    goal: FloatArray,
    start_velocity: FloatArray,
    goal_velocity: FloatArray,
    limits: JointLimits,
    sync: str = "time",
    given: tuple[float, float] | None = None,
) -> MotionResult:
    """Per-joint time-optimal profiles ``(start, v0) -> (goal, vf)``, synchronized by ``sync``.

    ``given = (t_0, duration)`` [s] asks for exactly that duration (all joints
    arrive together); it is refused when shorter than the slowest joint's minimum.
    """
    clock = time.perf_counter()
    if sync not in ("time", "none"):
        raise InvalidInput(f"sync = {sync!r} is not supported", loc=("sync",))
    _check_velocity("velocities", 0, start_velocity, limits.velocity)
    _check_velocity("velocities", 1, goal_velocity, limits.velocity)
    move = _Move(limits, start, goal, start_velocity, goal_velocity)
    if given is not None:
        mode, total = kernel.GIVEN, given[1]
    else:
        mode, total = (kernel.NONE if sync == "none" else kernel.SLOWEST), 0.0
    t0 = 0.0 if given is None else given[0]
    status, joint, minimum, breaks, coefficients = move.plan(mode, total, t0)
    notes: list[str] = []
    if status == kernel.TOO_SHORT:
        raise Infeasible(
            f"duration {total:.6g} s is too short: joint {joint} needs at least "
            f"{minimum[joint]:.9g} s within its limits",
            loc=("times",),
            extras={"joint": joint, "minimum_duration": float(minimum[joint])},
        )
    if status == kernel.NO_MOTION or (mode == kernel.NONE and minimum[joint] < 1e-9):
        raise InvalidInput(
            f"the slowest joint needs {minimum[joint]:.3g} s (below 1e-09 s): "
            "start equals goal, there is no motion to time",
            loc=("waypoints", 1),
        )
    if mode == kernel.SLOWEST:
        total = float(minimum[joint])
    if status == kernel.BLOCKED and given is None:  # a blocked duration: the next one that works
        later = move.next_common_duration(total)
        if later is not None:
            notes.append(
                f"joint {joint} cannot arrive exactly at the slowest joint's minimum "
                f"{total:.9g} s (a blocked duration of this profile family); all joints "
                f"arrive at {later[0]:.9g} s instead"
            )
            total, (status, joint, _, phases, counts) = later
            arrive = np.full(start.size, total)
            breaks, coefficients = kernel.stack_phases(
                start, goal, start_velocity, goal_velocity, phases, counts, arrive, t0
            )
    if status == kernel.BLOCKED:
        extras: dict[str, object] = {
            "joint": joint,
            "duration": total,
            "joint_minimum_duration": float(minimum[joint]),
        }
        hint = "use sync = 'none'"
        later = move.next_common_duration(total) if given is not None else None
        if later is not None:
            extras["next_common_duration"] = later[0]
            hint = f"the next duration every joint can meet is {later[0]:.9g} s"
        raise Infeasible(
            f"joint {joint} cannot arrive exactly at t = {total:.9g} s with its limits and "
            f"boundary velocities (its own minimum is {minimum[joint]:.9g} s); {hint}",
            loc=("times",) if given is not None else ("sync",),
            extras=extras,
        )
    arrival = minimum if mode == kernel.NONE else np.full(start.size, total)
    promises = _promises(start, goal, start_velocity, goal_velocity, arrival, t0, limits)
    shape = "seven-phase double-S (jerk-limited)" if limits.jerk_limited else "trapezoid/triangle"
    return MotionResult(
        trajectory=PiecewisePolynomial(breaks, coefficients),
        promises=promises,
        formulation=f"time-optimal 1-D profiles per joint, {shape}, sync = {sync}",
        solver="closed form (compiled per-joint profiles, cruise speed by Brent's method)",
        timings={"solve": time.perf_counter() - clock},
        notes=[f"joint {j}: minimum duration {m:.9g} s" for j, m in enumerate(minimum)]
        + notes
        + (
            ["sync = none: a joint that arrives early continues at its goal velocity"]
            if mode == kernel.NONE
            else []
        ),
        extras={"minimum_durations": minimum.tolist()},
    )


Solved = tuple[int, int, FloatArray, FloatArray, NDArray[np.int64]]
Planned = tuple[int, int, FloatArray, FloatArray, FloatArray]


@dataclass(frozen=True)
class _Move:
    """One two-state request: per-joint limits and states."""

    limits: JointLimits
    start: FloatArray
    goal: FloatArray
    start_velocity: FloatArray
    goal_velocity: FloatArray

    def _arrays(
        self,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Start, goal, their velocities, and the velocity, acceleration, jerk limits."""
        lim = self.limits
        return (
            self.start,
            self.goal,
            self.start_velocity,
            self.goal_velocity,
            lim.velocity,
            lim.acceleration,
            lim.jerk,
        )

    def solve(self, mode: int, duration: float) -> Solved:
        """The kernel's ``(status, joint, minimum, phases, counts)`` for ``mode``."""
        return kernel.solve_two_state(*self._arrays(), mode, duration)

    def plan(self, mode: int, duration: float, t0: float) -> Planned:
        """The kernel's ``(status, joint, minimum, breakpoints, coefficients)`` for ``mode``."""
        return kernel.plan_two_state(*self._arrays(), mode, duration, t0)

    def next_common_duration(self, total: float) -> tuple[float, Solved] | None:
        """The earliest duration after ``total`` (to 1e-9 relative) that every joint can meet.

        Scans ``total 1.01^k`` up to ten times ``total``, then bisects between the
        last blocked and the first common duration.
        """
        blocked = total
        for k in range(1, 233):
            trial = total * 1.01**k
            found = self.solve(kernel.GIVEN, trial)
            if found[0] == kernel.OK:
                break
            blocked = trial
        else:
            return None
        while trial - blocked > 1e-9 * trial:
            mid = 0.5 * (blocked + trial)
            attempt = self.solve(kernel.GIVEN, mid)
            if attempt[0] == kernel.OK:
                trial, found = mid, attempt
            else:
                blocked = mid
        return trial, found


def _promises(
    start: FloatArray,
    goal: FloatArray,
    start_velocity: FloatArray,
    goal_velocity: FloatArray,
    arrival: FloatArray,
    t0: float,
    limits: JointLimits,
) -> Promises:
    """Boundary states from the request at each joint's arrival time, and the limits.

    Zero end accelerations are promised only for jerk-limited profiles.
    """
    jerk_limited = limits.jerk_limited
    bc = BoundaryCondition
    p0, pf = start.tolist(), goal.tolist()
    v0, vf = start_velocity.tolist(), goal_velocity.tolist()
    ends = (t0 + arrival).tolist()
    boundary: list[BoundaryCondition] = []
    for j, t in enumerate(ends):
        boundary += (bc(t0, j, 0, p0[j]), bc(t0, j, 1, v0[j]))
        if jerk_limited:  # without a jerk limit the acceleration steps at the ends
            boundary.append(bc(t0, j, 2, 0.0))
        boundary += (bc(t, j, 0, pf[j]), bc(t, j, 1, vf[j]))
        if jerk_limited:
            boundary.append(bc(t, j, 2, 0.0))
    bounds = {1: limits.velocity, 2: limits.acceleration}
    if jerk_limited:
        bounds[3] = limits.jerk
    return Promises(boundary=boundary, continuity_order=2 if jerk_limited else 1, limits=bounds)
