"""``POST /v1/trajectories/{id}/retarget``: the request in plain numbers, the answer back."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from typing import Any

import numpy as np

from schemas.cartesian import MeetingState, TrackingSummary
from schemas.retarget import (
    RetargetLink,
    RetargetRequest,
    RetargetResponse,
    TrackObservation,
    TrackRetargetResponse,
)
from schemas.trajectories import JointLimits
from service.adapters.motion import body_fields
from service.adapters.robots import robot_from_spec, target_pose
from service.setpoints import motion_of
from service.storage import StoredMotion
from solvers.cartesian import ConveyorPart, certify_track, default_min_manipulability
from solvers.cartesian.retrack import retrack
from solvers.errors import InvalidInput
from solvers.trajectory.result import CertifiedMotion, certify_motion
from solvers.trajectory.retarget import retarget
from solvers.trajectory.time_optimal import JointLimits as SolverLimits
from solvers.trajectory.time_optimal import State

__all__ = ["limits_for", "plan_retarget", "plan_track_observation", "retargeted_to"]


def limits_for(request: RetargetRequest, body: dict[str, Any], trajectory_id: str) -> JointLimits:
    """The request's limits, else the ones stored with the trajectory; a 422 naming ``limits``."""
    if request.limits is not None:
        return request.limits
    stored = body.get("limits")
    if stored is None:
        raise InvalidInput(
            f"limits are required: trajectory {trajectory_id} was stored without limits "
            "(its request gave none)",
            loc=("limits",),
        )
    return JointLimits.model_validate(stored)


def _vector(name: str, values: list[float] | None, dof: int) -> np.ndarray:
    if values is None:
        return np.zeros(dof)
    if len(values) != dof:
        raise InvalidInput(
            f"target.{name} has {len(values)} entries; the trajectory has {dof} joints",
            loc=("target", name),
        )
    return np.asarray(values, dtype=float)


def _solver_limits(limits: JointLimits, dof: int) -> SolverLimits:
    arrays = {}
    for name in ("velocity", "acceleration", "jerk"):
        values = getattr(limits, name)
        if values is None and name != "jerk":
            raise InvalidInput(
                f"retarget needs limits.velocity and limits.acceleration; limits.{name} is missing",
                loc=("limits", name),
            )
        if values is not None and len(values) != dof:
            raise InvalidInput(
                f"limits.{name} has {len(values)} entries; the trajectory has {dof} joints",
                loc=("limits", name),
            )
        arrays[name] = np.full(dof, math.inf) if values is None else np.asarray(values, float)
    return SolverLimits(arrays["velocity"], arrays["acceleration"], arrays["jerk"])


def plan_retarget(
    stored: StoredMotion,
    request: RetargetRequest,
    limits: JointLimits,
    max_samples: int,
) -> RetargetResponse:
    """Plan, certify and sample the retarget of ``stored`` (runs in a worker thread)."""
    dof = stored.dof
    target = State(
        _vector("position", request.target.position, dof),
        _vector("velocity", request.target.velocity, dof),
        _vector("acceleration", request.target.acceleration, dof),
    )
    solver_limits = _solver_limits(limits, dof)
    if not solver_limits.jerk_limited and np.any(target.acceleration != 0.0):
        raise InvalidInput(
            "target.acceleration needs limits.jerk: without it the acceleration steps freely",
            loc=("target", "acceleration"),
        )
    motion = retarget(motion_of(stored), request.at, target, solver_limits)
    certified = certify_motion(motion, strict=request.strict)
    return RetargetResponse(
        **body_fields(certified, "retarget", request.sample_rate, max_samples),
        retargeted_from=RetargetLink(id=stored.id, at=request.at),
        limits=limits,
    )


def retargeted_to(body_text: str) -> tuple[str, float] | None:
    """The ``retargeted_to`` link of a stored answer, if any."""
    link = json.loads(body_text).get("retargeted_to")
    return None if link is None else (str(link["id"]), float(link["at"]))


def plan_track_observation(
    stored: StoredMotion, observation: TrackObservation, max_samples: int, time_budget: float
) -> TrackRetargetResponse:
    """Retarget a stored track answer to a re-observed part (runs in a worker thread)."""
    track = observation.track
    robot = robot_from_spec(track.robot, track.limits)
    if stored.dof != robot.dof:
        raise InvalidInput(
            f"track.robot has {robot.dof} joints; the stored answer has {stored.dof}",
            loc=("track", "robot"),
        )
    pose = target_pose(robot, observation.position, observation.orientation, "position")
    velocity = np.asarray(observation.velocity, dtype=float)
    if velocity.size != robot.position_dim:
        raise InvalidInput(
            f"velocity has {velocity.size} coordinates; {robot.name} needs {robot.position_dim}",
            loc=("velocity",),
        )
    at = observation.t
    part = ConveyorPart(pose.position - velocity * at, velocity, pose.orientation)
    threshold = (
        default_min_manipulability(robot)
        if track.min_manipulability is None
        else track.min_manipulability
    )
    result, whole = retrack(
        robot,
        motion_of(stored),
        at,
        part,
        tracking_time=track.tracking_time,
        min_manipulability=threshold,
        max_meeting_time=track.max_meeting_time,
        knot_interval=track.knot_interval,
        tracking_tolerance=track.tracking_tolerance,
        time_budget=time_budget,
    )
    certified, report = certify_track(robot, result, strict=track.strict)
    shown = CertifiedMotion(replace(certified.motion, trajectory=whole), certified.certificate)
    body = body_fields(shown, "track", track.sample_rate, max_samples)
    body["diagnostics"].notes.extend(
        [
            *result.notes,
            "the certificate covers the motion from t on (the kept part is the "
            "stored answer's, certified with it)",
        ]
    )
    meet = result.part.pose(result.meeting_time)
    return TrackRetargetResponse(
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
        retargeted_from=RetargetLink(id=stored.id, at=at),
    )
