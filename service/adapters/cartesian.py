"""``POST /v1/trajectories/cartesian`` and ``/track``: request -> planner -> response."""

from __future__ import annotations

import time

import numpy as np

from schemas.cartesian import (
    CartesianDeviation,
    CartesianRequest,
    CartesianResponse,
    MeetingState,
    TrackingSummary,
    TrackRequest,
    TrackResponse,
)
from service.adapters.arm import scene_clearance_checks
from service.adapters.motion import body_fields
from service.adapters.robots import robot_from_spec, target_pose
from solvers.budget import Budget
from solvers.cartesian import (
    ConveyorPart,
    certify_straight_line,
    certify_track,
    default_min_manipulability,
    orientation_deviation,
    plan_straight_line,
    plan_track,
)
from solvers.errors import InvalidInput
from solvers.kinematics import Robot

__all__ = ["plan_cartesian_request", "plan_track_request"]

#: Segments of a straight line when neither ``segments`` nor ``tolerance`` is given.
DEFAULT_SEGMENTS = 10


def _margin(robot: Robot, requested: float | None) -> float:
    """The singularity margin: the request's, else the arm's default."""
    return default_min_manipulability(robot) if requested is None else requested


def plan_cartesian_request(
    request: CartesianRequest, max_samples: int, time_budget: float | None = None
) -> CartesianResponse:
    """Plan, certify and sample one straight-line request (runs in a planner worker).

    ``time_budget`` [s]: the line's refinement stops with ``solver-timeout`` once spent.
    """
    began = time.perf_counter()
    budget = None if time_budget is None else Budget(time_budget, hint="raise the tolerance")
    robot = robot_from_spec(request.robot, request.limits)
    goal = target_pose(robot, request.goal.position, request.goal.orientation, "goal")
    threshold = _margin(robot, request.min_manipulability)
    segments = request.segments
    if segments is None and request.tolerance is None:
        segments = DEFAULT_SEGMENTS
    result = plan_straight_line(
        robot,
        np.asarray(request.start, dtype=float),
        goal,
        segments=segments,
        tolerance=request.tolerance,
        timing=request.timing,
        min_manipulability=threshold,
        max_points=request.max_points,
        sample_rate=request.sample_rate,
        budget=budget,
    )
    planned = time.perf_counter()
    scene = scene_clearance_checks(
        request.robot,
        request.scene,
        request.margin,
        result.motion.trajectory,
        result.via_s,
        deadline=None if budget is None else budget.deadline,
    )
    certified, report = certify_straight_line(
        robot, result, strict=request.strict, extra_checks=scene
    )
    traj = result.motion.trajectory
    turned = orientation_deviation(robot, result.line, traj.breakpoints, traj.coefficients)
    body = body_fields(certified, f"cartesian_{request.timing}", request.sample_rate, max_samples)
    body["diagnostics"].timings.update(plan=planned - began, certify=time.perf_counter() - planned)
    body["diagnostics"].notes.extend(
        [
            f"{robot.name}: IK by {', '.join(result.scan.ik_methods)}; line scanned at "
            f"{result.scan.s.size} points",
            *result.notes,
        ]
    )
    return CartesianResponse(
        **body,
        cartesian_deviation=CartesianDeviation(
            max=report.max_sampled,
            t=report.t,
            s=report.s,
            bound=report.bound,
            evaluations=report.evaluations,
            max_orientation=None if turned is None else turned[0],
        ),
        via_points={
            "count": int(result.via_s.size),
            "s": result.via_s.tolist(),
            "t": traj.breakpoints.tolist(),
            "position": result.line.position(result.via_s).tolist(),
            "joints": result.via_q.tolist(),
        },
        min_manipulability=threshold,
        smallest_manipulability=float(np.min(result.scan.manipulability)),
    )


def plan_track_request(
    request: TrackRequest, max_samples: int, time_budget: float
) -> TrackResponse:
    """Plan, certify and sample one conveyor-tracking request (runs in a worker thread)."""
    began = time.perf_counter()
    robot = robot_from_spec(request.robot, request.limits)
    target = request.target
    pose = target_pose(robot, target.position, target.orientation, "target")
    if len(target.velocity) != robot.position_dim:
        raise InvalidInput(
            f"target.velocity has {len(target.velocity)} coordinates; {robot.name} needs "
            f"{robot.position_dim}",
            loc=("target", "velocity"),
        )
    threshold = _margin(robot, request.min_manipulability)
    part = ConveyorPart(pose.position, np.asarray(target.velocity, dtype=float), pose.orientation)
    result = plan_track(
        robot,
        np.asarray(request.start, dtype=float),
        part,
        tracking_time=request.tracking_time,
        min_manipulability=threshold,
        max_meeting_time=request.max_meeting_time,
        knot_interval=request.knot_interval,
        tracking_tolerance=request.tracking_tolerance,
        time_budget=time_budget,
    )
    planned = time.perf_counter()
    scene = scene_clearance_checks(
        request.robot,
        request.scene,
        request.margin,
        result.motion.trajectory,
        deadline=began + time_budget,
    )
    certified, report = certify_track(robot, result, strict=request.strict, extra_checks=scene)
    body = body_fields(certified, "track", request.sample_rate, max_samples)
    body["diagnostics"].timings.update(plan=planned - began, certify=time.perf_counter() - planned)
    body["diagnostics"].notes.extend(result.notes)
    meet = result.part.pose(result.meeting_time)
    return TrackResponse(
        **body,
        meeting_time=result.meeting_time,
        meeting=MeetingState(
            position=meet.position.tolist(),
            velocity=result.part.velocity.tolist(),
            joints=result.meeting_q.tolist(),
            joint_velocity=result.meeting_qdot.tolist(),
        ),
        tracking=TrackingSummary(
            max_distance=report.max_sampled,
            bound=report.bound,
            t=report.t,
            knots=int(result.knot_times.size),
        ),
    )
