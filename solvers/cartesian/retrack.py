"""Retargeting a conveyor track when the part is seen again (卡式追蹤, online).

A new observation at time ``at`` (the part's measured position and velocity)
replaces the part model: ``p(t) = p_at + v (t - at)``. The stored motion is
kept up to ``at``; from there the same planner as :mod:`._track` searches the
earliest feasible meeting after ``at``, with the approach a quintic from the
old motion's exact state at ``at`` (position, velocity, acceleration) to the
meeting state, then tracks the part through IK knots. The meeting again
matches the part's pose and velocity; the certificate (:func:`._track.certify_track`)
covers the new motion from ``at`` on, including the jump of position,
velocity and acceleration across ``at``.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from solvers.cartesian._certificate import motion_pieces
from solvers.cartesian._deviation import certified_deviation
from solvers.cartesian._track import (
    MAX_KNOTS,
    ConveyorPart,
    TrackResult,
    _Candidate,
    _feasible,
    _NotFeasible,
    _Planner,
    _search,
)
from solvers.certificate import Promises
from solvers.errors import Infeasible, InvalidInput
from solvers.kinematics import Pose, Robot, task_of
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.polynomial import quintic
from solvers.trajectory.result import MotionResult
from solvers.trajectory.retarget import joined, state_at

__all__ = ["retrack"]

FloatArray = NDArray[np.float64]


class _Replanner(_Planner):
    """The track planner from a moving state at ``at``; meeting times relative to ``at``."""

    def __init__(self, base: _Planner, at: float, velocity: FloatArray, acceleration: FloatArray):
        vars(self).update(vars(base))
        self.at = at
        self.velocity = velocity
        self.acceleration = acceleration

    def _approach(
        self, t: float, q: FloatArray, qdot: FloatArray, qddot: FloatArray
    ) -> MotionResult:
        return quintic(
            np.stack([self.start, q]),
            np.array([self.at, t]),
            np.stack([self.velocity, qdot]),
            np.stack([self.acceleration, qddot]),
            "given",
        )

    def _necessary(self, t: float, q: FloatArray, qdot: FloatArray) -> None:
        limits = self.robot.limits
        span = t - self.at
        for name, need, bound in (
            (
                "mean velocity |q_T - q_at| / (T - at)",
                np.abs(q - self.start) / span,
                limits.velocity,
            ),
            ("meeting velocity |qdot_T|", np.abs(qdot), limits.velocity),
            (
                "mean acceleration |qdot_T - qdot_at| / (T - at)",
                np.abs(qdot - self.velocity) / span,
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
        """Meeting ``t`` [s] after ``at`` (the search's clock starts at ``at``)."""
        found = super().attempt(self.at + t, knots)
        return replace(found, meeting_time=t)


def _motion(candidate: _Candidate, robot: Robot, at: float) -> MotionResult:
    """Approach and tracking from ``at``, with the old state at ``at`` as boundary promises."""
    approach, tracking = candidate.approach, candidate.tracking
    limits = robot.limits
    promises = Promises(
        boundary=[b for b in approach.promises.boundary if b.time == at]
        + list(tracking.promises.boundary),
        vias=[*approach.promises.vias, *tracking.promises.vias],
        continuity_order=1,
        limits={1: limits.velocity, 2: limits.acceleration},
        position_bounds=(limits.lower, limits.upper),
    )
    return MotionResult(
        trajectory=PiecewisePolynomial.concatenate([approach.trajectory, tracking.trajectory]),
        promises=promises,
        formulation="retargeted track: the old motion up to `at`, a quintic approach from its "
        "state there, cubic Hermite tracking through IK knots",
        solver=approach.solver,
        timings={**approach.timings, **tracking.timings},
    )


def retrack(
    robot: Robot,
    old: PiecewisePolynomial,
    at: float,
    part: ConveyorPart,
    *,
    tracking_time: float,
    min_manipulability: float,
    max_meeting_time: float = 30.0,
    knot_interval: float = 0.05,
    tracking_tolerance: float = 1e-4,
    time_budget: float = 20.0,
) -> tuple[TrackResult, PiecewisePolynomial]:
    """The new track from ``at`` (certify it with ``certify_track``) and the whole motion.

    ``part``: its pose is ``part.pose(t)`` on the trajectory's clock.
    """
    if not old.start_time <= at < old.end_time:
        raise InvalidInput(
            f"t = {at:.9g} s is outside the stored motion [{old.start_time:.9g}, "
            f"{old.end_time:.9g}) s",
            loc=("t",),
        )
    q, qdot, qddot = state_at(old, at)
    orientation = part.orientation
    if orientation is None and robot.can_orient():
        orientation = Pose.of(robot, q).orientation
    part = replace(part, orientation=orientation)
    task = task_of(robot, part.pose(at), loc=("orientation",))
    knots = max(1, math.ceil(tracking_time / knot_interval - 1e-9))
    base = _Planner(robot, q, part, task, tracking_time, knot_interval, min_manipulability)
    planner = _Replanner(base, at, qdot, qddot)
    candidate = _search(planner, max_meeting_time, knots, time_budget)
    notes = [f"kept the stored motion up to t = {at:.9g} s; the part re-observed there"]
    while True:
        absolute = replace(candidate, meeting_time=at + candidate.meeting_time)
        motion = _motion(absolute, robot, at)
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
                f"with {knots} tracking knots the new meeting no longer works: {why}",
                loc=("position",),
            )
        candidate = refined
    q_meet, qdot_meet = planner.meeting_state(absolute.meeting_time)
    result = TrackResult(
        motion=motion,
        part=part,
        task=task,
        meeting_time=absolute.meeting_time,
        meeting_q=q_meet,
        meeting_qdot=qdot_meet,
        knot_times=absolute.knot_times,
        tracking=report,
        tracking_tolerance=tracking_tolerance,
        min_manipulability=min_manipulability,
        notes=notes,
    )
    return result, joined(old, at, traj)
