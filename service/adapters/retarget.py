"""``POST /v1/trajectories/{id}/retarget``: the request in plain numbers, the answer back."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from schemas.retarget import RetargetLink, RetargetRequest, RetargetResponse
from schemas.trajectories import JointLimits
from service.adapters.motion import body_fields
from service.setpoints import motion_of
from service.storage import StoredMotion
from solvers.errors import InvalidInput
from solvers.trajectory._result import certify_motion
from solvers.trajectory.retarget import retarget
from solvers.trajectory.time_optimal import JointLimits as SolverLimits
from solvers.trajectory.time_optimal import State

__all__ = ["limits_for", "plan_retarget", "retargeted_to"]


def limits_for(request: RetargetRequest, body: dict[str, Any], trajectory_id: str) -> JointLimits:
    """The request's limits, else the ones stored with the trajectory; a 422 naming ``limits``."""
    if request.limits is not None:
        return request.limits
    stored = body.get("limits")
    if stored is None:
        raise InvalidInput(
            f"limits are required: trajectory {trajectory_id} was stored without its limits "
            "(only a retargeted answer stores them)",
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
