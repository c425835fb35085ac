"""``method = "time_optimal"``: the fastest motion the joint limits allow.

Between two states (two waypoints) every joint gets a time-optimal 1-D profile
(:mod:`solvers.trajectory._profile_kernel`) from any start position, velocity
and acceleration to any goal state: trapezoid/triangle under velocity and
acceleration limits, up to seven jerk phases when ``limits.jerk`` is given; a
start outside the velocity or acceleration limits is braked back within them
first (as Ruckig does). ``sync = "time"``: every joint arrives at the slowest
joint's minimum time, the others re-solved for that duration; ``sync =
"phase"``: when every boundary vector is parallel to the displacement, one
profile along the straight line in joint space (:mod:`._phase`), else time
sync (said in the notes); ``sync = "none"``: each joint arrives at its own
minimum time and then continues at its goal velocity and acceleration, so that
all coordinates share ``[t_0, t_M]``.

Through three or more waypoints: :mod:`solvers.trajectory._path_timing`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.certificate import BoundaryTable, Promises
from solvers.errors import Infeasible, InvalidInput
from solvers.trajectory import _profile_kernel as kernel
from solvers.trajectory._path_timing import time_optimal_path
from solvers.trajectory._phase import line_move
from solvers.trajectory._ppoly import PiecewisePolynomial
from solvers.trajectory._profiles import Limits1D
from solvers.trajectory.result import MotionResult
from solvers.trajectory.spec import TrajectorySpec

__all__ = ["JointLimits", "State", "time_optimal_from_spec", "time_optimal_two_state"]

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


def _refuse_nonzero(name: str, values: FloatArray, why: str) -> None:
    if np.any(values != 0.0):
        i, j = np.argwhere(values != 0.0)[0]
        raise InvalidInput(
            f"{name}[{i}][{j}] = {values[i, j]:g}: {why}", loc=(name, int(i), int(j))
        )


def time_optimal_from_spec(spec: TrajectorySpec) -> MotionResult:
    """Plan a ``time_optimal`` request (two states or a path through waypoints)."""
    limits = _joint_limits(spec)
    velocities = _end_values(spec, "velocities", spec.velocities)
    accelerations = _end_values(spec, "accelerations", spec.accelerations)
    given = None
    if spec.times is not None or spec.durations is not None:
        times = spec.absolute_times()
        given = (float(times[0]), float(times[-1] - times[0]))
    if spec.waypoints.shape[0] > 2:
        _refuse_nonzero(
            "velocities", velocities, "time_optimal through waypoints starts and ends at rest"
        )
        _refuse_nonzero(
            "accelerations", accelerations, "time_optimal through waypoints starts and ends at rest"
        )
        if spec.budget is not None:
            spec.budget.check("time_optimal through waypoints")
        result = time_optimal_path(spec.waypoints, limits.per_joint(), given=given)
        if spec.budget is not None:
            spec.budget.check("time_optimal through waypoints (path timing)")
        if given is not None:
            result.notes.append(
                "times/durations: only the total duration is used; the via times follow from "
                "the path timing"
            )
        return result
    if not limits.jerk_limited:
        _refuse_nonzero(
            "accelerations",
            accelerations,
            "without limits.jerk the acceleration "
            "steps freely, so an end acceleration cannot be met; give limits.jerk",
        )
    ends = np.ascontiguousarray(spec.waypoints, dtype=float)
    return time_optimal_two_state(
        State(ends[0], velocities[0], accelerations[0]),
        State(ends[1], velocities[1], accelerations[1]),
        limits,
        spec.sync,
        given,
        budget=spec.budget,
    )


@dataclass(frozen=True)
class State:
    """Per-joint position, velocity and acceleration (dof,) at one end of a motion."""

    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray

    @staticmethod
    def at_rest(position: FloatArray, velocity: FloatArray | None = None) -> State:
        """``position`` (and ``velocity``) at zero acceleration."""
        zero = np.zeros_like(position)
        return State(position, zero if velocity is None else velocity, zero)


@dataclass(frozen=True)
class JointLimits:
    """Per-joint magnitude limits (dof,); ``jerk = inf``: acceleration-limited only."""

    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray

    @property
    def jerk_limited(self) -> bool:
        """Whether the profiles are jerk-limited (a finite jerk limit on the first joint)."""
        return bool(np.isfinite(self.jerk[0]))

    def per_joint(self) -> list[Limits1D]:
        """The same limits as one :class:`Limits1D` per joint."""
        return [
            Limits1D(float(v), float(a), float(j))
            for v, a, j in zip(self.velocity, self.acceleration, self.jerk, strict=True)
        ]


_GOAL_KINDS = (
    ("velocities", "limits.velocity"),
    ("accelerations", "limits.acceleration"),
    (
        "accelerations",
        "limits.velocity (the velocity before the last jerk arc, v - a|a| / (2 jerk))",
    ),
)


def _check_goal(goal: State, limits: JointLimits) -> None:
    """A goal state outside the limits (or one only reachable through them) is infeasible."""
    vmax, amax, jmax = limits.velocity, limits.acceleration, limits.jerk
    kind, j = kernel.goal_over(goal.velocity, goal.acceleration, vmax, amax, jmax)
    if kind < 0:
        return
    name, what = _GOAL_KINDS[kind]
    bound = float((vmax, amax, vmax)[kind][j])
    vf, af = float(goal.velocity[j]), float(goal.acceleration[j])
    value = (vf, af, vf - af * abs(af) / (2.0 * float(jmax[j])))[kind]
    raise Infeasible(
        f"joint {j}: the goal {name}[1][{j}] cannot be reached within {what}[{j}] = "
        f"{bound:g} (value {value:g})",
        loc=(name, 1, j),
        extras={"joint": j, "value": value, "limit": bound},
    )


def time_optimal_two_state(
    start: State,
    goal: State,
    limits: JointLimits,
    sync: str = "time",
    given: tuple[float, float] | None = None,
    t0: float = 0.0,
    budget: Budget | None = None,
) -> MotionResult:
    """Per-joint time-optimal profiles ``start -> goal``, synchronized by ``sync``.

    The motion starts at ``t0`` [s]; ``given = (t_0, duration)`` [s] asks for
    exactly that duration from ``t_0`` (all joints arrive together); it is
    refused when shorter than the slowest joint's minimum. ``budget`` is
    checked after the kernel and before every further kernel call (the search
    for a later common duration), raising ``SolverTimeout`` once spent.
    """
    clock = time.perf_counter()
    if sync not in ("time", "phase", "none"):
        raise InvalidInput(f"sync = {sync!r} is not supported", loc=("sync",))
    _check_goal(goal, limits)
    notes: list[str] = []
    if sync == "phase":
        t0 = t0 if given is None else given[0]
        line = line_move(start, goal, limits, given, t0)
        if isinstance(line, str):
            notes.append(f"sync = phase: {line}; fell back to sync = time")
            sync = "time"
        else:
            breaks, coefficients, duration = line
            return _result(
                start,
                goal,
                limits,
                sync,
                breaks,
                coefficients,
                np.full(start.position.size, duration),
                t0,
                clock,
                notes,
                None,
            )
    move = _Move(limits, start, goal, budget)
    if given is not None:
        mode, total = kernel.GIVEN, given[1]
    else:
        mode, total = (kernel.NONE if sync == "none" else kernel.SLOWEST), 0.0
    t0 = t0 if given is None else given[0]
    status, joint, minimum, breaks, coefficients = move.plan(mode, total, t0)
    move.check("time_optimal: the joints' profiles")
    if status == kernel.NO_PROFILE:
        raise Infeasible(
            f"joint {joint}: no time-optimal profile reaches the goal state within the limits",
            loc=("waypoints", 1, joint),
            extras={"joint": joint},
        )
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
    slowest = float(minimum.max())
    if mode == kernel.SLOWEST and status == kernel.OK:
        total = float(breaks[-1] - t0)
        if total > slowest * (1.0 + 1e-12):
            notes.append(
                f"the slowest joint's minimum {slowest:.9g} s falls in a blocked interval of "
                f"durations of some joint (its extremal profiles leave a gap, as Ruckig's "
                f"blocks); all joints arrive at the interval's end {total:.9g} s"
            )
    elif mode == kernel.SLOWEST:
        total = slowest
    if status == kernel.BLOCKED and given is None:  # a family gap: the next duration that works
        later = move.next_common_duration(total)
        if later is not None:
            notes.append(
                f"joint {joint} cannot arrive exactly at {total:.9g} s (a blocked duration: no "
                f"profile of the families solved takes exactly it); all joints arrive at "
                f"{later[0]:.9g} s instead"
            )
            total, (status, joint, _, _, phases, counts) = later
            breaks, coefficients = move.stack(phases, counts, np.full(minimum.size, total), t0)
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
            f"boundary states (its own minimum is {minimum[joint]:.9g} s); {hint}",
            loc=("times",) if given is not None else ("sync",),
            extras=extras,
        )
    arrival = minimum if mode == kernel.NONE else np.full(start.position.size, total)
    if mode == kernel.NONE:
        _check_tail(goal, arrival, limits)
    return _result(
        start, goal, limits, sync, breaks, coefficients, arrival, t0, clock, notes, minimum
    )


def _check_tail(goal: State, arrival: FloatArray, limits: JointLimits) -> None:
    """With sync = none an early joint continues at its goal acceleration; refuse if that breaks."""
    tail = arrival.max() - arrival
    reached = np.abs(goal.velocity + goal.acceleration * tail)
    over = reached > limits.velocity * (1.0 + 1e-12)
    if over.any():
        j = int(np.argmax(over))
        raise Infeasible(
            f"sync = none: joint {j} arrives {tail[j]:.6g} s early and, continuing at its goal "
            f"acceleration {goal.acceleration[j]:g}, would reach |velocity| {reached[j]:.6g} > "
            f"limits.velocity[{j}] = {limits.velocity[j]:g}; use sync = 'time'",
            loc=("sync",),
            extras={"joint": j},
        )


def _result(
    start: State,
    goal: State,
    limits: JointLimits,
    sync: str,
    breaks: FloatArray,
    coefficients: FloatArray,
    arrival: FloatArray,
    t0: float,
    clock: float,
    notes: list[str],
    minimum: FloatArray | None,
) -> MotionResult:
    promises, braked = _promises(start, goal, arrival, t0, limits)
    shape = (
        "up to seven jerk phases (jerk-limited)" if limits.jerk_limited else ("trapezoid/triangle")
    )
    notes = notes + [
        f"joint {j}: starts outside its velocity/acceleration limits; braked back within them "
        f"first (its limits promise is max(limit, the brake's own peak))"
        for j in braked
    ]
    if minimum is not None:
        notes = [f"joint {j}: minimum duration {m:.9g} s" for j, m in enumerate(minimum)] + notes
    if sync == "none":
        notes.append("sync = none: a joint that arrives early continues at its goal velocity")
    return MotionResult(
        trajectory=PiecewisePolynomial(breaks, coefficients),
        promises=promises,
        formulation=f"time-optimal 1-D profiles per joint, {shape}, sync = {sync}",
        solver="closed form (compiled per-joint profiles, family parameter by Brent's method)",
        timings={"solve": time.perf_counter() - clock},
        notes=notes,
        extras={} if minimum is None else {"minimum_durations": minimum.tolist()},
    )


Solved = tuple[int, int, float, FloatArray, FloatArray, NDArray[np.int64]]
Planned = tuple[int, int, FloatArray, FloatArray, FloatArray]


@dataclass(frozen=True)
class _Move:
    """One two-state request: per-joint limits and states."""

    limits: JointLimits
    start: State
    goal: State
    budget: Budget | None = None

    def check(self, phase: str) -> None:
        """Raise ``SolverTimeout`` when the request's budget is spent."""
        if self.budget is not None:
            self.budget.check(phase)

    def _states(
        self,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        s, g = self.start, self.goal
        return s.position, g.position, s.velocity, g.velocity, s.acceleration, g.acceleration

    def _limit_arrays(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        return self.limits.velocity, self.limits.acceleration, self.limits.jerk

    def solve(self, mode: int, duration: float) -> Solved:
        """The kernel's ``(status, joint, minimum, phases, counts)`` for ``mode``."""
        self.check("time_optimal: the search for a common duration")
        return kernel.solve_states(*self._states(), *self._limit_arrays(), mode, duration)

    def plan(self, mode: int, duration: float, t0: float) -> Planned:
        """The kernel's ``(status, joint, minimum, breakpoints, coefficients)`` for ``mode``."""
        return kernel.plan_states(*self._states(), *self._limit_arrays(), mode, duration, t0)

    def stack(
        self, phases: FloatArray, counts: NDArray[np.int64], arrival: FloatArray, t0: float
    ) -> tuple[FloatArray, FloatArray]:
        """The joints' phases as one piecewise cubic."""
        return kernel.stack_states(
            *self._states(), phases, counts, arrival, t0, self.limits.jerk_limited
        )

    def next_common_duration(self, total: float) -> tuple[float, Solved] | None:
        """The earliest duration from ``total`` on that every joint can meet.

        First the blocked intervals of the joints' extremal profiles
        (``AT_LEAST``); should a joint's fixed-time families still miss that
        duration, a scan ``total 1.01^k`` up to ten times ``total``, then a
        bisection between the last blocked and the first common duration.
        """
        found = self.solve(kernel.AT_LEAST, total)
        if found[0] == kernel.OK:
            return found[2], found
        blocked = trial = found[2]
        for k in range(1, 233):
            trial = blocked * 1.01**k
            found = self.solve(kernel.GIVEN, trial)
            if found[0] == kernel.OK:
                break
        else:
            return None
        blocked = trial / 1.01
        while trial - blocked > 1e-9 * trial:
            mid = 0.5 * (blocked + trial)
            attempt = self.solve(kernel.GIVEN, mid)
            if attempt[0] == kernel.OK:
                trial, found = mid, attempt
            else:
                blocked = mid
        return trial, found


def _columns(
    start: State, goal: State, arrival: FloatArray, t0: float, limits: JointLimits, orders: int
) -> tuple[
    FloatArray, NDArray[np.int64], NDArray[np.int64], FloatArray, FloatArray, FloatArray, FloatArray
]:
    return kernel.promise_columns(
        start.position,
        goal.position,
        start.velocity,
        goal.velocity,
        start.acceleration,
        goal.acceleration,
        limits.velocity,
        limits.acceleration,
        limits.jerk,
        np.ascontiguousarray(arrival, dtype=float),
        float(t0),
        orders,
    )


def braked_bounds(start: State, limits: JointLimits) -> tuple[FloatArray, FloatArray, list[int]]:
    """Velocity and acceleration bounds to promise, and the joints that start outside the limits.

    A joint whose start is outside its limits (or heads out of them) is braked
    first; over the brake its velocity may still exceed the limit: its bound is
    the largest of the limit, the start and the brake's own peak.
    """
    *_, vbound, abound, braked = _columns(
        start, start, np.zeros(start.position.size), 0.0, limits, 0
    )
    return vbound, abound, np.flatnonzero(braked).tolist()


def _promises(
    start: State, goal: State, arrival: FloatArray, t0: float, limits: JointLimits
) -> tuple[Promises, list[int]]:
    """Boundary states from the request at each joint's arrival time, and the limits.

    End accelerations are promised only for jerk-limited profiles. The
    conditions are one :class:`BoundaryTable` of columns, joint by joint: for
    each order, the start at ``t0`` and the goal at the joint's arrival
    (``kernel.promise_columns``, which also brakes the starts for the bounds).
    """
    jerk_limited = limits.jerk_limited
    count = 3 if jerk_limited else 2  # without a jerk limit the acceleration steps at the ends
    times, joints, orders, values, vbound, abound, braked = _columns(
        start, goal, arrival, t0, limits, count
    )
    boundary = BoundaryTable(times, joints, orders, values, [None] * times.size)
    bounds = {1: vbound, 2: abound}
    if jerk_limited:
        bounds[3] = limits.jerk
    promises = Promises(boundary=boundary, continuity_order=2 if jerk_limited else 1, limits=bounds)
    return promises, np.flatnonzero(braked).tolist()
