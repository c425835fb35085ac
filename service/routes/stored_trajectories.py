"""Stored trajectories: `GET /v1/trajectories/{id}`, its `/table`, `/stream`, `/retarget`."""

from __future__ import annotations

import json
import threading
from typing import Annotated, Any, Literal, TypeVar

from fastapi import APIRouter, Body, Header, Path, Query, Request
from fastapi.responses import PlainTextResponse, Response, StreamingResponse
from starlette.concurrency import run_in_threadpool

from schemas import Problem
from schemas.examples.retarget import RETARGET_EXAMPLES, TRACK_OBSERVATION_EXAMPLES
from schemas.retarget import (
    RetargetRequest,
    RetargetResponse,
    TrackObservation,
    TrackRetargetResponse,
)
from schemas.setpoints import MAX_SETPOINT_RATE, SetpointTable
from schemas.trajectories import TrajectoryBody
from service.adapters.retarget import limits_for, plan_retarget, plan_track_observation
from service.answers import answer_response, plain_answer, sample_cap
from service.errors import NotFound
from service.retargets import board_of
from service.setpoints import (
    csv_table,
    joint_trajectory_response,
    motion_of,
    setpoint_times,
    setpoints,
)
from service.storage import Storage, StoredMotion
from service.stored import StorageDep, get_storage
from service.streaming import StreamLimit, Switch, host_slots_folder, setpoint_events
from service.timing import TimedRoute
from solvers.errors import InvalidInput

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["stored trajectories"], route_class=TimedRoute)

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
#: The stream's own: 503 when ``max_streams`` streams are running.
STREAM_RESPONSES: dict[int | str, dict[str, object]] = {
    **RESPONSES,
    503: {"model": Problem, "description": "Too many streams at once (max_streams)"},
    200: {"content": {"text/event-stream": {}}},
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
    responses=STREAM_RESPONSES,
)
def stream(
    request: Request,
    trajectory_id: TrajectoryId,
    storage: StorageDep,
    rate: Rate,
    realtime: Annotated[
        bool, Query(description="pace events in wall-clock time; false: as fast as read")
    ] = True,
    last_event_id: Annotated[
        int | None,
        Header(
            ge=0,
            le=10**9,
            description="resume after this setpoint index (sent by an SSE client on reconnect)",
        ),
    ] = None,
) -> StreamingResponse:
    """`data: {"t", "position", "velocity", "acceleration"}` per setpoint, then `event: end`.

    Follows retargets: `event: retarget` with `data: {"id", "at", "from_index"}`,
    then the new trajectory's setpoints. Event ids are setpoint indices on the
    shared grid `t_0 + k / rate`; `Last-Event-ID: k` resumes at `k + 1`.
    """
    max_samples = request.app.state.settings.max_samples
    trajectory = motion_of(_motion(storage, trajectory_id))
    times = setpoint_times(trajectory, rate, max_samples)
    board = board_of(request.app)
    board.load_chain(storage, trajectory_id)
    current = [trajectory_id]

    def follow() -> Switch | None:
        link = board.next(current[0])
        if link is None:
            return None
        new_id, at = link
        new = motion_of(_motion(storage, new_id))
        current[0] = new_id
        return Switch(new_id, at, new, setpoint_times(new, rate, max_samples))

    first = 0 if last_event_id is None else last_event_id + 1
    events = _stream_limit(request).admit(
        setpoint_events(trajectory, times, realtime, first, follow)
    )
    return StreamingResponse(
        request.app.state.metrics.track_stream(events),
        media_type="text/event-stream",
        headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"},
    )


_limit_lock = threading.Lock()


def _stream_limit(request: Request) -> StreamLimit:
    """The app's :class:`StreamLimit` (``max_streams``), made on first use."""
    state = request.app.state
    with _limit_lock:
        limit: StreamLimit | None = getattr(state, "stream_limit", None)
        if limit is None:
            folder = host_slots_folder(state.settings.streams_dir)
            limit = state.stream_limit = StreamLimit(state.settings.max_streams, folder)
    return limit


AnswerT = TypeVar("AnswerT", RetargetResponse, TrackRetargetResponse)


def _keep_retarget(storage: Storage, old_id: str, answer: AnswerT) -> AnswerT:
    new_id = storage.save_trajectory(plain_answer(answer))
    already = storage.link_retarget(old_id, new_id, answer.retargeted_from.at)
    if already is not None:
        raise InvalidInput(
            f"trajectory {old_id} was retargeted to {already} meanwhile; retarget that one",
            loc=("path", "trajectory_id"),
            extras={"retargeted_to": already},
        )
    return answer.model_copy(update={"id": new_id})


def _retargetable(storage: Storage, trajectory_id: str) -> tuple[StoredMotion, dict[str, Any]]:
    """The stored motion and answer; a 404 if there is none, a 422 if already retargeted."""
    stored = _motion(storage, trajectory_id)
    text = storage.trajectory_body(trajectory_id)
    old_body: dict[str, Any] = json.loads(text) if text is not None else {}
    if "retargeted_to" in old_body:
        already = old_body["retargeted_to"]["id"]
        raise InvalidInput(
            f"trajectory {trajectory_id} was already retargeted to {already}; retarget that one",
            loc=("path", "trajectory_id"),
            extras={"retargeted_to": already},
        )
    return stored, old_body


async def _store_and_link(request: Request, old_id: str, answer: AnswerT) -> AnswerT:
    storage = get_storage(request)
    kept = await run_in_threadpool(_keep_retarget, storage, old_id, answer)
    board_of(request.app).record(old_id, str(kept.id), answer.retargeted_from.at)
    return kept


@router.post(
    "/{trajectory_id}/retarget",
    summary="Retarget a stored (running) motion: same up to `at`, then time-optimal to a new goal",
    response_model=RetargetResponse,
    responses=RESPONSES,
)
async def retarget_trajectory(
    request: Request,
    trajectory_id: TrajectoryId,
    storage: StorageDep,
    body: Annotated[RetargetRequest, Body(openapi_examples=RETARGET_EXAMPLES)],
) -> Response:
    """A new stored trajectory (own `id`): the old one up to `at`, then the fastest motion.

    It starts from the old motion's exact state at `at` (position, velocity,
    acceleration) and its certificate proves continuity there and the limits
    over the whole motion. A running `/stream` of the old id follows it.
    """
    stored, old_body = _retargetable(storage, trajectory_id)
    limits = limits_for(body, old_body, trajectory_id)
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_retarget, stored, body, limits, sample_cap(settings)
    )
    return await answer_response(await _store_and_link(request, trajectory_id, answer))


@router.post(
    "/track/{trajectory_id}/observation",
    summary="The tracked part seen again: retarget a stored track answer to meet it",
    response_model=TrackRetargetResponse,
    responses=RESPONSES,
)
async def observe_track(
    request: Request,
    trajectory_id: TrajectoryId,
    storage: StorageDep,
    body: Annotated[TrackObservation, Body(openapi_examples=TRACK_OBSERVATION_EXAMPLES)],
) -> Response:
    """A new stored answer: the old motion up to `t`, then a new meeting and tracking.

    The approach starts from the stored motion's exact state at `t` and meets
    the part as re-observed (position and velocity at `t`) in pose and
    velocity. A running `/stream` of the old id follows it.
    """
    stored, old_body = _retargetable(storage, trajectory_id)
    if old_body.get("method") != "track":
        raise InvalidInput(
            f"trajectory {trajectory_id} is a {old_body.get('method')!r} answer, not a track "
            "answer; use /v1/trajectories/{id}/retarget",
            loc=("path", "trajectory_id"),
        )
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_track_observation, stored, body, sample_cap(settings), settings.solve_timeout
    )
    return await answer_response(await _store_and_link(request, trajectory_id, answer))
