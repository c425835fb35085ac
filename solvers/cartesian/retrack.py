"""Retargeting a conveyor track when the part is seen again (卡式追蹤, online).

A new observation at time ``at`` (the part's measured position and velocity)
replaces the part model: ``p(t) = p_at + v (t - at)``. The stored motion is
kept up to ``at``; from there the track planner of :mod:`._track` (one
:class:`TrackPlanner`, started at ``at`` in the old motion's exact state there:
position, velocity, acceleration) searches the earliest feasible meeting after
``at``, approaches it with a quintic and tracks the part through IK knots. The
meeting again matches the part's pose and velocity; the certificate
(:func:`._track.certify_track`) covers the new motion from ``at`` on, including
the jump of position, velocity and acceleration across ``at``.
"""

from __future__ import annotations

import math
from dataclasses import replace

from solvers.cartesian._track import (
    ConveyorPart,
    TrackPlanner,
    TrackResult,
    search_meeting,
    track_result,
)
from solvers.errors import InvalidInput
from solvers.kinematics import Pose, Robot, task_of
from solvers.trajectory import PiecewisePolynomial
from solvers.trajectory.retarget import joined, state_at

__all__ = ["retrack"]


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

    ``part``: its pose is ``part.pose(t)`` on the trajectory's clock; the
    meeting is searched in ``(at, at + max_meeting_time]``.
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
    planner = TrackPlanner(
        robot,
        q,
        part,
        task,
        tracking_time,
        knot_interval,
        min_manipulability,
        start_time=at,
        start_velocity=qdot,
        start_acceleration=qddot,
    )
    candidate = search_meeting(planner, max_meeting_time, knots, time_budget)
    result = track_result(
        planner,
        candidate,
        knots,
        tracking_tolerance=tracking_tolerance,
        formulation="retargeted track: the old motion up to `at`, a quintic approach from its "
        "state there, cubic Hermite tracking through IK knots",
        notes=[f"kept the stored motion up to t = {at:.9g} s; the part re-observed there"],
        loc=("position",),
    )
    return result, joined(old, at, result.motion.trajectory)
