"""``POST /v1/trajectories``: request model -> one :class:`TrajectorySpec` -> one call -> response.

:func:`to_spec` translates (ragged rows, per-joint lengths, the fields the
client set, the robot of a ``cartesian`` request); :func:`plan_request` makes
the one call into the solvers, :func:`solvers.trajectory.solve` (per-method
field checks, planning, certificate, samples), and translates its one result.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from schemas.trajectories import TrajectoryRequest, TrajectoryResponse
from service.adapters.motion import body_fields
from service.adapters.robots import tool_velocity_matrix
from solvers.budget import Budget
from solvers.errors import InvalidInput
from solvers.trajectory import (
    TRAJECTORY_METHODS,
    ToolVelocities,
    TrajectorySpec,
    as_matrix,
    solve,
)

__all__ = ["plan_request", "to_spec"]


def _vector(name: str, values: list[float] | None, dof: int) -> np.ndarray | None:
    if values is None:
        return None
    if len(values) != dof:
        raise InvalidInput(
            f"{name} has {len(values)} entries; expected dof = {dof}", loc=tuple(name.split("."))
        )
    return np.asarray(values, dtype=float)


def to_spec(request: TrajectoryRequest) -> TrajectorySpec:
    """Translate and cross-check the request (ragged rows, per-joint vector lengths)."""
    n = len(request.waypoints)
    dof = len(request.waypoints[0])
    waypoints = as_matrix("waypoints", request.waypoints, n, dof, allow_nan=False)
    velocities = (
        None
        if request.velocities is None
        else as_matrix("velocities", request.velocities, n, dof, allow_nan=True)
    )
    accelerations = (
        None
        if request.accelerations is None
        else as_matrix("accelerations", request.accelerations, n, dof, allow_nan=True)
    )
    blend = None
    if request.blend_acceleration is not None:
        raw = request.blend_acceleration
        if raw and isinstance(raw[0], list):
            blend = as_matrix("blend_acceleration", raw, n, dof, allow_nan=False)
        else:
            blend = _vector("blend_acceleration", raw, dof)  # type: ignore[arg-type]
    given = _given_fields(request)
    tool = None
    if request.via_velocities == "cartesian":
        robot, twists = tool_velocity_matrix(request, n)
        tool = ToolVelocities(robot, twists)
    else:
        reads = TRAJECTORY_METHODS.info(request.method).fields
        for name in ("robot", "tool_velocities"):
            if name in given and name in reads:
                raise InvalidInput(
                    f"{name} is only used with via_velocities = 'cartesian'; leave it out, or "
                    "set via_velocities = 'cartesian'",
                    loc=(name,),
                )
    limits = request.limits
    return TrajectorySpec(
        method=request.method,
        waypoints=waypoints,
        times=None if request.times is None else np.asarray(request.times, dtype=float),
        durations=None if request.durations is None else np.asarray(request.durations, dtype=float),
        velocities=velocities,
        accelerations=accelerations,
        via_velocities=request.via_velocities,
        blend_acceleration=blend,
        max_velocity=_vector("limits.velocity", limits.velocity if limits else None, dof),
        max_acceleration=_vector(
            "limits.acceleration", limits.acceleration if limits else None, dof
        ),
        max_jerk=_vector("limits.jerk", limits.jerk if limits else None, dof),
        sync=request.sync,
        pass_through=request.pass_through,
        sample_rate=request.sample_rate,
        options={"objective": _objective(request)},
        tool=tool,
        given=given,
    )


def _given_fields(request: TrajectoryRequest) -> frozenset[str]:
    """The fields the client set (a field set to null counts as not given)."""
    return frozenset(
        name for name in request.model_fields_set if getattr(request, name) is not None
    )


def _objective(request: TrajectoryRequest) -> str:
    """``"jerk"`` or ``"snap"`` from ``objective`` and its alias ``min_snap``."""
    objective = request.objective.removeprefix("min_")
    if request.min_snap is None:
        return objective
    wanted = "snap" if request.min_snap else "jerk"
    if "objective" in request.model_fields_set and objective != wanted:
        raise InvalidInput(
            f"min_snap = {str(request.min_snap).lower()} asks for objective {wanted!r}, but "
            f"objective = {request.objective!r}; give one of them, or both alike",
            loc=("min_snap",),
        )
    return wanted


def plan_request(
    request: TrajectoryRequest, max_samples: int, time_budget: float | Budget | None = None
) -> TrajectoryResponse:
    """Plan, certify and sample one request (runs in a planner worker).

    ``time_budget`` [s] (or a running :class:`~solvers.budget.Budget`): the
    planner stops itself with ``solver-timeout`` once it is spent.
    """
    spec = to_spec(request)
    if isinstance(time_budget, Budget):
        spec = replace(spec, budget=time_budget)
    elif time_budget is not None:
        spec = replace(spec, budget=Budget(time_budget, hint="solve_timeout of the service"))
    certified = solve(spec, max_samples=max_samples, strict=request.strict)
    return TrajectoryResponse(**body_fields(certified, request.method))
