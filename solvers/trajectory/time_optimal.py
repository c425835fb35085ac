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
from solvers.trajectory._path_timing import time_optimal_path
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._profiles import (
    Limits1D,
    Profile,
    fixed_time_profile,
    minimum_time_profile,
)
from solvers.trajectory._result import MotionResult
from solvers.trajectory.planner import TrajectorySpec, register_method

__all__ = ["time_optimal_two_state"]

FloatArray = NDArray[np.float64]


def _joint_limits(spec: TrajectorySpec) -> list[Limits1D]:
    if spec.max_velocity is None or spec.max_acceleration is None:
        missing = "velocity" if spec.max_velocity is None else "acceleration"
        raise InvalidInput(
            f"method 'time_optimal' needs limits.velocity and limits.acceleration; "
            f"limits.{missing} is missing",
            loc=("limits", missing),
        )
    jerk = spec.max_jerk if spec.max_jerk is not None else np.full(spec.dof, math.inf)
    return [
        Limits1D(float(v), float(a), float(j))
        for v, a, j in zip(spec.max_velocity, spec.max_acceleration, jerk, strict=True)
    ]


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


@register_method("time_optimal")
def _time_optimal(spec: TrajectorySpec) -> MotionResult:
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
        result = time_optimal_path(spec.waypoints, limits, given=given)
        if given is not None and spec.waypoints.shape[0] > 2:
            result.notes.append(
                "times/durations: only the total duration is used; the via times follow from "
                "the path timing"
            )
        return result
    return time_optimal_two_state(
        spec.waypoints[0], spec.waypoints[1], velocities[0], velocities[1], limits, spec.sync, given
    )


def _check_velocity(name: str, row: int, values: FloatArray, limits: list[Limits1D]) -> None:
    for j, (v, lim) in enumerate(zip(values, limits, strict=True)):
        if abs(v) > lim.velocity:
            what = "goal" if row else "start"
            raise Infeasible(
                f"joint {j}: the {what} velocity {name}[{row}][{j}] = {v:g} cannot be reached "
                f"within limits.velocity[{j}] = {lim.velocity:g}",
                loc=(name, row, j),
                extras={"joint": j, "velocity": float(v), "limit": lim.velocity},
            )


def time_optimal_two_state(
    start: FloatArray,
    goal: FloatArray,
    start_velocity: FloatArray,
    goal_velocity: FloatArray,
    limits: list[Limits1D],
    sync: str = "time",
    given: tuple[float, float] | None = None,
) -> MotionResult:
    """Per-joint time-optimal profiles ``(start, v0) -> (goal, vf)``, synchronized by ``sync``.

    ``given = (t_0, duration)`` [s] asks for exactly that duration (all joints
    arrive together); it is refused when shorter than the slowest joint's minimum.
    """
    clock = time.perf_counter()
    _check_velocity("velocities", 0, start_velocity, limits)
    _check_velocity("velocities", 1, goal_velocity, limits)
    dof = start.size
    fastest = [
        minimum_time_profile(lim, float(p0), float(pf), float(v0), float(vf))
        for lim, p0, pf, v0, vf in zip(
            limits, start, goal, start_velocity, goal_velocity, strict=True
        )
    ]
    minimum = [p.duration for p in fastest]
    slowest = int(np.argmax(minimum))
    t0 = 0.0 if given is None else given[0]
    if given is not None and given[1] < minimum[slowest] * (1.0 - 1e-12):
        raise Infeasible(
            f"duration {given[1]:.6g} s is too short: joint {slowest} needs at least "
            f"{minimum[slowest]:.9g} s within its limits",
            loc=("times",),
            extras={"joint": slowest, "minimum_duration": minimum[slowest]},
        )
    if sync not in ("time", "none"):
        raise InvalidInput(f"sync = {sync!r} is not supported", loc=("sync",))
    if given is None and minimum[slowest] < 1e-9:
        raise InvalidInput(
            f"the slowest joint needs {minimum[slowest]:.3g} s (below 1e-09 s): "
            "start equals goal, there is no motion to time",
            loc=("waypoints", 1),
        )
    notes: list[str] = []
    if sync == "none" and given is None:
        profiles, arrival = fastest, minimum
    else:
        total = minimum[slowest] if given is None else given[1]
        move = _Move(limits, start, goal, start_velocity, goal_velocity, fastest)
        found = move.at_duration(total)
        if isinstance(found, int) and given is None:  # a blocked duration: the next one that works
            later = move.next_common_duration(total)
            if later is not None:
                notes.append(
                    f"joint {found} cannot arrive exactly at the slowest joint's minimum "
                    f"{total:.9g} s (a blocked duration of this profile family); all joints "
                    f"arrive at {later[0]:.9g} s instead"
                )
                total, found = later
        if isinstance(found, int):
            extras: dict[str, object] = {
                "joint": found,
                "duration": total,
                "joint_minimum_duration": minimum[found],
            }
            hint = "use sync = 'none'"
            later = move.next_common_duration(total) if given is not None else None
            if later is not None:
                extras["next_common_duration"] = later[0]
                hint = f"the next duration every joint can meet is {later[0]:.9g} s"
            raise Infeasible(
                f"joint {found} cannot arrive exactly at t = {total:.9g} s with its limits and "
                f"boundary velocities (its own minimum is {minimum[found]:.9g} s); {hint}",
                loc=("times",) if given is not None else ("sync",),
                extras=extras,
            )
        profiles, arrival = found, [total] * dof
    traj = _stack(profiles, arrival, t0)
    promises = _promises(start, goal, start_velocity, goal_velocity, arrival, t0, limits)
    jerk = not math.isinf(limits[0].jerk)
    shape = "seven-phase double-S (jerk-limited)" if jerk else "trapezoid/triangle"
    return MotionResult(
        trajectory=traj,
        promises=promises,
        formulation=f"time-optimal 1-D profiles per joint, {shape}, sync = {sync}",
        solver="closed form (per-joint profiles, cruise speed by Brent's method)",
        timings={"solve": time.perf_counter() - clock},
        notes=[f"joint {j}: minimum duration {m:.9g} s" for j, m in enumerate(minimum)]
        + notes
        + (
            ["sync = none: a joint that arrives early continues at its goal velocity"]
            if sync == "none" and given is None
            else []
        ),
        extras={"minimum_durations": minimum},
    )


@dataclass(frozen=True)
class _Move:
    """One two-state request: per-joint limits, states and fastest profiles."""

    limits: list[Limits1D]
    start: FloatArray
    goal: FloatArray
    start_velocity: FloatArray
    goal_velocity: FloatArray
    fastest: list[Profile]

    def at_duration(self, total: float) -> list[Profile] | int:
        """Every joint re-solved to arrive at ``total`` [s], or the first joint that cannot."""
        out: list[Profile] = []
        for j, own in enumerate(self.fastest):
            if own.duration == total:
                out.append(own)
                continue
            profile = fixed_time_profile(
                self.limits[j],
                float(self.start[j]),
                float(self.goal[j]),
                total,
                float(self.start_velocity[j]),
                float(self.goal_velocity[j]),
            )
            if profile is None:
                return j
            out.append(profile)
        return out

    def next_common_duration(self, total: float) -> tuple[float, list[Profile]] | None:
        """The earliest duration after ``total`` (to 1e-9 relative) that every joint can meet.

        Scans ``total 1.01^k`` up to ten times ``total``, then bisects between the
        last blocked and the first common duration.
        """
        blocked = total
        for k in range(1, 233):
            trial = total * 1.01**k
            found = self.at_duration(trial)
            if not isinstance(found, int):
                break
            blocked = trial
        else:
            return None
        while trial - blocked > 1e-9 * trial:
            mid = 0.5 * (blocked + trial)
            attempt = self.at_duration(mid)
            if isinstance(attempt, int):
                blocked = mid
            else:
                trial, found = mid, attempt
        return trial, found


def _stack(profiles: list[Profile], arrival: list[float], t0: float) -> PiecewisePolynomial:
    """Common breakpoints; a joint that arrives early continues at its goal velocity."""
    end = t0 + max(arrival)
    per_joint: list[tuple[FloatArray, FloatArray]] = []
    for profile, own in zip(profiles, arrival, strict=True):
        if own > 0.0:
            breaks, coefficients = profile.pieces(t0)
        else:
            breaks = np.array([t0])
            coefficients = np.zeros((0, 4))
        if end - breaks[-1] > 1e-12 * max(1.0, abs(end)):
            tail = _tail(profile, coefficients, breaks)
            breaks = np.append(breaks, end)
            coefficients = np.vstack([coefficients, tail])
        else:
            breaks[-1] = end
        per_joint.append((breaks, coefficients))
    return PiecewisePolynomial.stack_coordinates(per_joint)


def _tail(profile: Profile, coefficients: FloatArray, breaks: FloatArray) -> FloatArray:
    """The constant-velocity continuation after a joint's own arrival."""
    if coefficients.shape[0] == 0:
        return np.array([profile.start_position, profile.start_velocity, 0.0, 0.0])
    h = breaks[-1] - breaks[-2]
    c = coefficients[-1]
    position = c[0] + c[1] * h + c[2] * h * h + c[3] * h**3
    velocity = c[1] + 2.0 * c[2] * h + 3.0 * c[3] * h * h
    return np.array([position, velocity, 0.0, 0.0])


def _promises(
    start: FloatArray,
    goal: FloatArray,
    start_velocity: FloatArray,
    goal_velocity: FloatArray,
    arrival: list[float],
    t0: float,
    limits: list[Limits1D],
) -> Promises:
    """Boundary states from the request at each joint's arrival time, and the limits.

    Zero end accelerations are promised only for jerk-limited profiles.
    """
    jerk_limited = not math.isinf(limits[0].jerk)
    boundary: list[BoundaryCondition] = []
    for j in range(start.size):
        t_end = t0 + arrival[j]
        for t, p, v in ((t0, start[j], start_velocity[j]), (t_end, goal[j], goal_velocity[j])):
            boundary.append(BoundaryCondition(t, j, 0, float(p)))
            boundary.append(BoundaryCondition(t, j, 1, float(v)))
            if jerk_limited:  # without a jerk limit the acceleration steps at the ends
                boundary.append(BoundaryCondition(t, j, 2, 0.0))
    bounds = {
        1: np.array([lim.velocity for lim in limits]),
        2: np.array([lim.acceleration for lim in limits]),
    }
    if jerk_limited:
        bounds[3] = np.array([lim.jerk for lim in limits])
    return Promises(boundary=boundary, continuity_order=2 if jerk_limited else 1, limits=bounds)
