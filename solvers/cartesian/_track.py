"""Cartesian tracking of a part on a conveyor (卡式追蹤控制).

The part is at ``p(t) = p_0 + v t`` with a constant orientation. For a meeting
time ``T`` the hand must be at ``p(T)`` moving with ``v``:

* meeting configuration ``q_T = IK(p(T))`` (seeded with the start, same elbow
  branch) and joint velocity ``qdot_T = J(q_T)^+ [v; 0]`` (the pseudo-inverse;
  the meeting point must keep ``min_manipulability``, so ``J`` is never singular);
* tracking: IK knots every ``knot_interval`` over ``[T, T + tracking_time]``,
  joint velocities from the Jacobian at each knot, cubic Hermite segments
  between them (the engine's ``cubic`` with given via velocities);
* approach: one quintic from the start state at ``t_0`` (rest at ``start`` and
  ``t_0 = 0`` for :func:`plan_track`; the stored motion's state at ``at`` for
  :func:`solvers.cartesian.retrack.retrack`) to ``(q_T, qdot_T, qddot_T)``,
  ``qddot_T`` the tracking's initial acceleration (so the joint motion is C2 at
  the meeting).

``T`` is feasible when every IK exists, the manipulability margin holds and
the whole motion stays within the joint position, velocity and acceleration
limits (exact from the polynomials). The earliest feasible ``T`` after ``t_0``
is found on a grid of ``max_meeting_time / 400`` and refined by bisection to
1e-6 s between the last infeasible and the first feasible grid time
(:func:`search_meeting`); :func:`track_result` then doubles the knots until
the proven tracking distance meets ``tracking_tolerance``. Both planners (a new
track and a retargeted one) are this one :class:`TrackPlanner`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from solvers.cartesian._certificate import evaluate_joints, hand_pose_checks, motion_pieces
from solvers.cartesian._deviation import DeviationReport, certified_deviation
from solvers.cartesian._line import describe_point
from solvers.cartesian._straight import check_start
from solvers.certificate import DEFAULT_TOLERANCE, CheckResult, Promises
from solvers.errors import Infeasible, InvalidInput, SolverTimeout, TooLarge
from solvers.kinematics import (
    Pose,
    Robot,
    Task,
    inverse_kinematics,
    joint_velocities_from_tool,
    manipulability,
    task_jacobian,
    task_of,
)
from solvers.trajectory import CertifiedMotion, MotionResult, PiecewisePolynomial, certify_motion
from solvers.trajectory.polynomial import cubic, quintic

__all__ = [
    "ConveyorPart",
    "TrackPlanner",
    "TrackResult",
    "certify_track",
    "plan_track",
    "search_meeting",
    "track_result",
]

FloatArray = NDArray[np.float64]

#: Most IK knots in the tracking phase.
MAX_KNOTS = 4000
#: Grid steps over ``(0, max_meeting_time]`` searched for the first feasible meeting.
GRID_STEPS = 400


@dataclass(frozen=True, eq=False)
class ConveyorPart:
    """The part: position at t = 0 [m], constant velocity [m/s], orientation (or None)."""

    position: FloatArray
    velocity: FloatArray
    orientation: float | FloatArray | None = None

    def pose(self, t: float) -> Pose:
        """The part's pose at time ``t`` [s]."""
        return Pose(self.position + t * self.velocity, self.orientation)

    def distance_at(self, times: FloatArray, points: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Hand-to-part distance [m] at ``times`` (``DistanceFunction`` shape)."""
        t = np.asarray(times, dtype=float)
        where = self.position + t[:, None] * self.velocity
        return np.linalg.norm(np.asarray(points) - where, axis=1), t


@dataclass(frozen=True, eq=False)
class TrackResult:
    """Approach and tracking as one motion, and what its certificate needs."""

    motion: MotionResult
    part: ConveyorPart
    task: Task
    meeting_time: float
    meeting_q: FloatArray
    meeting_qdot: FloatArray
    knot_times: FloatArray
    tracking: DeviationReport
    tracking_tolerance: float
    min_manipulability: float
    notes: list[str] = field(default_factory=list)


class _NotFeasible(Exception):
    """A meeting time that does not work, and why (for the final message)."""


def _task_velocity(robot: Robot, part: ConveyorPart, task: Task) -> FloatArray:
    if task is Task.POSE:
        return np.concatenate([part.velocity, np.zeros(robot.pose_dim - robot.position_dim)])
    return np.asarray(part.velocity, dtype=float)


def _within_limits(robot: Robot, traj: PiecewisePolynomial, what: str) -> None:
    limits = robot.limits
    for derivative, bound in ((1, limits.velocity), (2, limits.acceleration)):
        peaks, times = traj.max_abs(derivative)
        over = np.flatnonzero(peaks > bound * (1 + 1e-9))
        if over.size:
            j = int(over[0])
            name = "velocity" if derivative == 1 else "acceleration"
            raise _NotFeasible(
                f"{what}: joint {j} reaches |{name}| = {peaks[j]:.4g} at t = {times[j]:.4g} s "
                f"> limit {bound[j]:.4g}"
            )
    lo, hi = traj.value_range(0)
    for j in range(robot.dof):
        if lo[j] < limits.lower[j] - 1e-9 or hi[j] > limits.upper[j] + 1e-9:
            raise _NotFeasible(
                f"{what}: joint {j} spans [{lo[j]:.4g}, {hi[j]:.4g}] outside its position limits "
                f"[{limits.lower[j]:.4g}, {limits.upper[j]:.4g}]"
            )


@dataclass(frozen=True, eq=False)
class _Candidate:
    meeting_time: float
    approach: MotionResult
    tracking: MotionResult
    knot_times: FloatArray


class TrackPlanner:
    """Everything fixed for one request; :meth:`attempt` tries one meeting time.

    The approach starts at time ``start_time`` [s] in the state ``start``,
    ``start_velocity``, ``start_acceleration`` (rest when not given).
    """

    def __init__(
        self,
        robot: Robot,
        start: FloatArray,
        part: ConveyorPart,
        task: Task,
        tracking_time: float,
        knot_interval: float,
        min_manipulability: float,
        *,
        start_time: float = 0.0,
        start_velocity: FloatArray | None = None,
        start_acceleration: FloatArray | None = None,
    ) -> None:
        self.robot = robot
        self.start = start
        self.start_time = float(start_time)
        rest = np.zeros(robot.dof)
        self.start_velocity = rest if start_velocity is None else start_velocity
        self.start_acceleration = rest if start_acceleration is None else start_acceleration
        self.part = part
        self.task = task
        self.tracking_time = tracking_time
        self.knot_interval = knot_interval
        self.min_manipulability = min_manipulability
        self.task_velocity = _task_velocity(robot, part, task)

    def _ik(self, t: float, seed: FloatArray) -> FloatArray:
        try:
            sol = inverse_kinematics(
                self.robot,
                self.part.pose(t),
                seed,
                keep_branch=True,
                label=f"the part at t = {t:.4g} s",
                loc=("target",),
            )
        except Infeasible as exc:
            raise _NotFeasible(exc.detail) from exc
        measure = float(manipulability(task_jacobian(self.robot, sol.q, self.task))[0])
        if measure < self.min_manipulability:
            raise _NotFeasible(
                f"the part at t = {t:.4g} s (position "
                f"{describe_point(self.part.pose(t).position)}) is too close to a singular "
                f"configuration: manipulability {measure:.3g} < min_manipulability "
                f"{self.min_manipulability:.3g}"
            )
        return sol.q

    def joint_velocities(self, q: FloatArray) -> FloatArray:
        """``J(q)^+ [v; 0]`` for each row of ``q``: the joints' share of the part's motion."""
        twists = np.tile(self.task_velocity, (np.atleast_2d(q).shape[0], 1))
        try:
            return joint_velocities_from_tool(self.robot, q, twists, field="target.velocity")
        except Infeasible as exc:
            raise _NotFeasible(exc.detail) from exc

    def meeting_state(self, t: float) -> tuple[FloatArray, FloatArray]:
        """Meeting configuration and joint velocity for meeting time ``t``."""
        q = self._ik(t, self.start)
        return q, self.joint_velocities(q)[0]

    def _approach(
        self, t: float, q: FloatArray, qdot: FloatArray, qddot: FloatArray
    ) -> MotionResult:
        return quintic(
            np.stack([self.start, q]),
            np.array([self.start_time, t]),
            np.stack([self.start_velocity, qdot]),
            np.stack([self.start_acceleration, qddot]),
            "given",
        )

    def _tracking(self, t: float, q: FloatArray, knots: int) -> tuple[MotionResult, FloatArray]:
        times = t + np.linspace(0.0, self.tracking_time, knots + 1)
        qs = [q]
        for tk in times[1:]:
            qs.append(self._ik(float(tk), qs[-1]))
        q_array = np.asarray(qs)
        step = np.max(np.abs(np.diff(q_array, axis=0)))
        if step > 0.5:
            raise _NotFeasible(
                f"the joints jump by {step:.3g} rad between tracking knots: the part passes "
                "through a singular region"
            )
        return cubic(q_array, times, self.joint_velocities(q_array), "given"), times

    def _necessary(self, t: float, q: FloatArray, qdot: FloatArray) -> None:
        """Cheap conditions every feasible approach meets (mean value theorem).

        Some time in (t_0, t) has ``|qdot| >= |q_T - q_0| / (t - t_0)`` and
        ``|qddot| >= |qdot_T - qdot_0| / (t - t_0)``; and ``|qdot_T|`` itself must
        be within the limit.
        """
        limits = self.robot.limits
        span = t - self.start_time
        for name, need, bound in (
            (
                "mean velocity |q_T - q_0| / (T - t_0)",
                np.abs(q - self.start) / span,
                limits.velocity,
            ),
            ("meeting velocity |qdot_T|", np.abs(qdot), limits.velocity),
            (
                "mean acceleration |qdot_T - qdot_0| / (T - t_0)",
                np.abs(qdot - self.start_velocity) / span,
                limits.acceleration,
            ),
        ):
            over = np.flatnonzero(need > bound * (1 + 1e-9))
            if over.size:
                j = int(over[0])
                raise _NotFeasible(
                    f"meeting at t = {t:.4g} s: joint {j} needs {name} = {need[j]:.4g} > limit "
                    f"{bound[j]:.4g}"
                )

    def attempt(self, t: float, knots: int) -> _Candidate:
        """Plan approach and tracking for meeting time ``t``; raise ``_NotFeasible`` if not."""
        q, qdot = self.meeting_state(t)
        self._necessary(t, q, qdot)
        tracking, times = self._tracking(t, q, knots)
        qddot = tracking.trajectory.evaluate([t], 2)[0]
        approach = self._approach(t, q, qdot, qddot)
        _within_limits(self.robot, approach.trajectory, "approach")
        _within_limits(self.robot, tracking.trajectory, "tracking")
        return _Candidate(t, approach, tracking, times)


def _feasible(planner: TrackPlanner, t: float, knots: int) -> tuple[_Candidate | None, str]:
    try:
        return planner.attempt(t, knots), ""
    except _NotFeasible as exc:
        return None, str(exc)


def _out_of_reach_for_good(robot: Robot, part: ConveyorPart, t: float) -> bool:
    """True once the part is beyond the reach bound and moving away from the base.

    ``|p(t)|^2`` is a convex quadratic in ``t``: past its minimum it only grows.
    """
    where = part.position + t * part.velocity
    return bool(np.linalg.norm(where) > robot.reach() and where @ part.velocity > 0.0)


def search_meeting(
    planner: TrackPlanner, max_meeting_time: float, knots: int, time_budget: float
) -> _Candidate:
    """The earliest feasible meeting in ``(t_0, t_0 + max_meeting_time]`` (module docstring)."""
    deadline = time.monotonic() + time_budget
    grid = planner.start_time + np.linspace(0.0, max_meeting_time, GRID_STEPS + 1)[1:]
    last_bad = planner.start_time
    reasons: list[tuple[float, str]] = []
    found: _Candidate | None = None
    for t in grid:
        if time.monotonic() > deadline:
            raise SolverTimeout(
                f"the meeting-time search used its budget of {time_budget:g} s at t = {t:.4g} s "
                f"of max_meeting_time = {max_meeting_time:g} s (from t = "
                f"{planner.start_time:.4g} s) without a feasible meeting; lower max_meeting_time",
                loc=("max_meeting_time",),
                extras={"searched_until": float(t), "time_budget": time_budget},
            )
        if _out_of_reach_for_good(planner.robot, planner.part, float(t)):
            reasons.append((float(t), "the part leaves the arm's reach for good"))
            break
        found, why = _feasible(planner, float(t), knots)
        if found is not None:
            break
        last_bad = float(t)
        reasons.append((float(t), why))
    if found is None:
        shown = "; ".join(f"t = {t:.4g} s: {why}" for t, why in reasons[-3:])
        raise Infeasible(
            f"no meeting time up to max_meeting_time = {max_meeting_time:g} s works within the "
            f"limits ({shown})",
            loc=("target",),
            extras={"max_meeting_time": max_meeting_time},
        )
    lo, hi = last_bad, found.meeting_time
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        candidate, _ = _feasible(planner, mid, knots)
        if candidate is None:
            lo = mid
        else:
            hi, found = mid, candidate
    return found


def _combine(candidate: _Candidate, planner: TrackPlanner, formulation: str) -> MotionResult:
    """Approach and tracking as one motion; the start state at ``t_0`` is a promise."""
    approach, tracking = candidate.approach, candidate.tracking
    limits = planner.robot.limits
    promises = Promises(
        boundary=[b for b in approach.promises.boundary if b.time == planner.start_time]
        + list(tracking.promises.boundary),
        vias=[*approach.promises.vias, *tracking.promises.vias],
        continuity_order=1,
        limits={1: limits.velocity, 2: limits.acceleration},
        position_bounds=(limits.lower, limits.upper),
    )
    return MotionResult(
        trajectory=PiecewisePolynomial.concatenate([approach.trajectory, tracking.trajectory]),
        promises=promises,
        formulation=formulation,
        solver=approach.solver,
        timings={**approach.timings, **tracking.timings},
    )


def track_result(
    planner: TrackPlanner,
    candidate: _Candidate,
    knots: int,
    *,
    tracking_tolerance: float,
    formulation: str,
    notes: list[str],
    loc: tuple[str, ...],
) -> TrackResult:
    """The motion of ``candidate``, with the knots doubled until tracking meets its tolerance.

    Raises :class:`Infeasible` (at ``loc``) when the meeting fails with more knots.
    """
    robot, part = planner.robot, planner.part
    while True:
        motion = _combine(candidate, planner, formulation)
        traj = motion.trajectory
        report = certified_deviation(
            robot,
            part.distance_at,
            traj.evaluate,
            motion_pieces(traj.breakpoints[1:], traj.coefficients[1:]),
            target=tracking_tolerance,
            target_speed=float(np.linalg.norm(part.velocity)),
        )
        if report.bound <= tracking_tolerance or 2 * knots > MAX_KNOTS:
            break
        knots *= 2
        notes.append(f"tracking strayed {report.bound:.3g} m: {knots} knots")
        refined, why = _feasible(planner, candidate.meeting_time, knots)
        if refined is None:
            raise Infeasible(
                f"with {knots} tracking knots the meeting at t = {candidate.meeting_time:.6g} s "
                f"no longer works: {why}",
                loc=loc,
            )
        candidate = refined
    q_meet, qdot_meet = planner.meeting_state(candidate.meeting_time)
    return TrackResult(
        motion=motion,
        part=part,
        task=planner.task,
        meeting_time=candidate.meeting_time,
        meeting_q=q_meet,
        meeting_qdot=qdot_meet,
        knot_times=candidate.knot_times,
        tracking=report,
        tracking_tolerance=tracking_tolerance,
        min_manipulability=planner.min_manipulability,
        notes=notes,
    )


def plan_track(
    robot: Robot,
    start: FloatArray,
    part: ConveyorPart,
    *,
    tracking_time: float,
    min_manipulability: float,
    max_meeting_time: float = 30.0,
    knot_interval: float = 0.05,
    tracking_tolerance: float = 1e-4,
    time_budget: float = 20.0,
) -> TrackResult:
    """Earliest feasible meeting, approach and tracking for ``part`` (see the module text).

    ``time_budget`` [s]: the meeting-time grid search gives up with
    :class:`SolverTimeout` after this long.
    """
    start_q = check_start(robot, start)
    if part.position.size != robot.position_dim or part.velocity.size != robot.position_dim:
        raise InvalidInput(
            f"target.position and target.velocity need {robot.position_dim} coordinates for "
            f"{robot.name}",
            loc=("target",),
        )
    orientation = part.orientation
    if orientation is None and robot.can_orient():
        orientation = Pose.of(robot, start_q).orientation
    part = replace(part, orientation=orientation)
    task = task_of(robot, part.pose(0.0), loc=("target",))
    knots = max(1, math.ceil(tracking_time / knot_interval - 1e-9))
    if knots > MAX_KNOTS:
        raise TooLarge(
            f"tracking_time / knot_interval = {knots} knots exceeds the cap of {MAX_KNOTS}",
            loc=("knot_interval",),
            extras={"limit": MAX_KNOTS},
        )
    planner = TrackPlanner(
        robot, start_q, part, task, tracking_time, knot_interval, min_manipulability
    )
    candidate = search_meeting(planner, max_meeting_time, knots, time_budget)
    return track_result(
        planner,
        candidate,
        knots,
        tracking_tolerance=tracking_tolerance,
        formulation="quintic approach from rest + cubic Hermite tracking through IK knots",
        notes=[],
        loc=("target",),
    )


def certify_track(
    robot: Robot,
    result: TrackResult,
    *,
    strict: bool = True,
    extra_checks: Sequence[CheckResult] = (),
) -> tuple[CertifiedMotion, DeviationReport]:
    """Certify the joint motion (engine) and the meeting and tracking (FK, J qdot)."""
    traj = result.motion.trajectory
    b, c = traj.breakpoints, traj.coefficients
    t_meet = result.meeting_time
    checks: list[CheckResult] = hand_pose_checks(
        robot,
        result.task,
        b,
        c,
        [t_meet],
        [result.part.pose(t_meet)],
        "boundary",
        DEFAULT_TOLERANCE,
    )
    q = evaluate_joints(b, c, np.array([t_meet]))
    qdot = evaluate_joints(b, c, np.array([t_meet]), derivative=1)
    twist = task_jacobian(robot, q, result.task)[0] @ qdot[0]
    wanted = _task_velocity(robot, result.part, result.task)
    k = robot.position_dim
    for quantity, got, want in (
        ("hand_velocity", twist[:k], wanted[:k]),
        ("hand_angular_velocity", twist[k:], wanted[k:]),
    ):
        if got.size == 0:
            continue
        err = float(np.linalg.norm(got - want))
        scale = max(1.0, float(np.linalg.norm(want)))
        checks.append(
            CheckResult(
                "boundary",
                quantity,
                0.0,
                err,
                err,
                math.isfinite(err) and err <= DEFAULT_TOLERANCE * scale,
                t=t_meet,
                note="|J(q) qdot - part velocity| at the meeting time, from the polynomial "
                "(FK and Jacobian in floats: error not bounded)",
                tolerance=DEFAULT_TOLERANCE * scale,
                scale=scale,
            )
        )
    knots = hand_pose_checks(
        robot,
        result.task,
        b,
        c,
        [float(t) for t in result.knot_times],
        [result.part.pose(float(t)) for t in result.knot_times],
        "via",
        DEFAULT_TOLERANCE,
    )
    for quantity in ("hand_position", "hand_orientation"):
        group = [ch for ch in knots if ch.quantity == quantity]
        if group:
            # the knot furthest beyond its own tolerance: ok exactly when every knot is
            worst = max(group, key=lambda ch: (not ch.ok, ch.residual / (ch.tolerance or 1.0)))
            checks.append(
                replace(
                    worst,
                    note=f"largest of {len(group)} tracking knots: hand vs part (FK)",
                    ok=all(ch.ok for ch in group),
                )
            )
    tracking_pieces = motion_pieces(b[1:], c[1:])

    def motion(times: FloatArray) -> FloatArray:
        return evaluate_joints(b, c, times)

    report = certified_deviation(
        robot,
        result.part.distance_at,
        motion,
        tracking_pieces,
        target=result.tracking_tolerance,
        target_speed=float(np.linalg.norm(result.part.velocity)),
    )
    checks.append(
        CheckResult(
            "feasibility",
            "tracking_distance",
            result.tracking_tolerance,
            report.bound,
            max(0.0, report.bound - result.tracking_tolerance),
            report.bound <= result.tracking_tolerance,
            t=report.t,
            note="largest hand-to-part distance while tracking: measured "
            f"{report.max_sampled:.3g} m at t = {report.t:.6g} s, proven bound "
            f"{report.bound:.3g} m",
            tolerance=0.0,
            scale=result.tracking_tolerance,
            error=max(0.0, report.bound - report.max_sampled),
        )
    )
    certified = certify_motion(result.motion, strict=strict, extra_checks=[*checks, *extra_checks])
    return certified, report
