"""Stored trajectories: ``GET /v1/trajectories/{id}``, its ``/table`` and its ``/stream``."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Path, Query, Request
from fastapi.responses import PlainTextResponse, Response, StreamingResponse

from schemas._base import Problem
from schemas.setpoints import MAX_SETPOINT_RATE, SetpointTable
from schemas.trajectories import TrajectoryBody
from service.errors import NotFound
from service.setpoints import (
    csv_table,
    joint_trajectory_response,
    motion_of,
    setpoint_times,
    setpoints,
)
from service.storage import StoredMotion
from service.stored import StorageDep
from service.streaming import setpoint_events

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["stored trajectories"])

TrajectoryId = Annotated[str, Path(description="the `id` of a stored answer", max_length=64)]
Rate = Annotated[
    float,
    Query(
        gt=0.0,
        le=MAX_SETPOINT_RATE,
        allow_inf_nan=False,
        description=f"setpoints per second [Hz], 0 < rate <= {MAX_SETPOINT_RATE:g}",
    ),
]
RESPONSES: dict[int | str, dict[str, object]] = {
    404: {"model": Problem, "description": "No trajectory with this id"},
    413: {"model": Problem, "description": "More setpoints than max_samples"},
    422: {"model": Problem, "description": "Invalid query parameter"},
}


def _motion(storage: StorageDep, trajectory_id: str) -> StoredMotion:
    stored = storage.trajectory_motion(trajectory_id)
    if stored is None:
        raise NotFound("trajectory", trajectory_id)
    return stored


@router.get(
    "/{trajectory_id}",
    summary="A stored trajectory answer, as it was returned",
    response_model=TrajectoryBody,
    responses=RESPONSES,
)
def get_trajectory(trajectory_id: TrajectoryId, storage: StorageDep) -> Response:
    """Return the answer stored by `?store=true`, byte for byte (extra fields included)."""
    body = storage.trajectory_body(trajectory_id)
    if body is None:
        raise NotFound("trajectory", trajectory_id)
    return Response(content=body, media_type="application/json")


@router.get(
    "/{trajectory_id}/table",
    summary="The offline setpoint table of a stored trajectory (JSON or CSV)",
    response_model=SetpointTable,
    responses={**RESPONSES, 200: {"content": {"text/csv": {}}}},
)
def get_table(
    request: Request,
    trajectory_id: TrajectoryId,
    storage: StorageDep,
    rate: Rate,
    format: Literal["json", "csv", "joint_trajectory"] = "json",
) -> Response | SetpointTable:
    """Position, velocity and acceleration per joint at `t_0 + k / rate`, `t_M` last."""
    stored = _motion(storage, trajectory_id)
    samples = setpoints(stored, rate, request.app.state.settings.max_samples)
    if format == "csv":
        return PlainTextResponse(csv_table(samples), media_type="text/csv")
    if format == "joint_trajectory":  # ROS 2 trajectory_msgs/JointTrajectory
        return joint_trajectory_response(storage, trajectory_id, samples)
    return SetpointTable(
        id=trajectory_id,
        rate=rate,
        dof=stored.dof,
        t=samples.t.tolist(),
        position=samples.position.tolist(),
        velocity=samples.velocity.tolist(),
        acceleration=samples.acceleration.tolist(),
    )


@router.get(
    "/{trajectory_id}/stream",
    summary="Server-Sent Events: one setpoint an event, paced in real time",
    response_class=StreamingResponse,
    responses={**RESPONSES, 200: {"content": {"text/event-stream": {}}}},
)
def stream(
    request: Request,
    trajectory_id: TrajectoryId,
    storage: StorageDep,
    rate: Rate,
    realtime: Annotated[
        bool, Query(description="pace events in wall-clock time; false: as fast as read")
    ] = True,
) -> StreamingResponse:
    """`data: {"t", "position", "velocity", "acceleration"}` per setpoint, then `event: end`."""
    trajectory = motion_of(_motion(storage, trajectory_id))
    times = setpoint_times(trajectory, rate, request.app.state.settings.max_samples)
    return StreamingResponse(
        request.app.state.metrics.track_stream(setpoint_events(trajectory, times, realtime)),
        media_type="text/event-stream",
        headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"},
    )
