"""``/v1/programs``: teach points, list and delete programs, replay them as trajectories."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Path, Query, Request, Response
from starlette.concurrency import run_in_threadpool

from schemas import MAX_WAYPOINTS, Problem
from schemas.examples.programs import (
    POINT_EXAMPLES,
    PROGRAM_EXAMPLES,
    RECORDING_EXAMPLES,
    REPLAY_EXAMPLES,
)
from schemas.programs import (
    MAX_PROGRAM_PAGE,
    PointCreate,
    Program,
    ProgramCreate,
    ProgramList,
    ProgramPoint,
    ProgramSummary,
    RecordingRequest,
    RecordingResponse,
    ReplayRequest,
)
from schemas.trajectories import TrajectoryResponse
from service.adapters.programs import (
    check_limits,
    check_point,
    point_model,
    program_model,
    record,
    replay,
)
from service.answers import answer_response, plain_answer, sample_cap
from service.costs import refuse_costly_trajectory
from service.errors import NotFound
from service.storage import ProgramRecord, Storage
from service.stored import StorageDep, StoreQuery, idempotency_key, keep_if_asked
from solvers.errors import TooLarge

__all__ = ["router"]

router = APIRouter(prefix="/v1/programs", tags=["programs"])

ProgramId = Annotated[str, Path(description="the `id` of a program", max_length=64)]
RESPONSES: dict[int | str, dict[str, object]] = {
    404: {"model": Problem, "description": "No program with this id"},
    413: {"model": Problem, "description": "A size cap was exceeded"},
    422: {"model": Problem, "description": "Invalid input, infeasible replay or failed check"},
}


def _program(storage: Storage, program_id: str) -> ProgramRecord:
    program = storage.program(program_id)
    if program is None:
        raise NotFound("program", program_id)
    return program


@router.post("", status_code=201, summary="Create an empty program", responses=RESPONSES)
def create_program(
    request: Request,
    body: Annotated[ProgramCreate, Body(openapi_examples=PROGRAM_EXAMPLES)],
    storage: StorageDep,
) -> Program:
    """A program has a name, a number of joints, and optionally a default speed and limits.

    With an `Idempotency-Key` used before, the earlier program is answered and
    nothing new is created (a client's retry is safe).
    """
    check_limits(body)
    limits = None if body.limits is None else body.limits.model_dump(exclude_none=True)
    created = storage.create_program(
        body.name, body.dof, body.speed, limits, idempotency_key=idempotency_key(request)
    )
    return program_model(created)


@router.get("", summary="List programs, oldest first")
def list_programs(
    storage: StorageDep,
    limit: Annotated[int, Query(ge=1, le=MAX_PROGRAM_PAGE)] = 100,
    offset: Annotated[int, Query(ge=0, le=10**9)] = 0,
) -> ProgramList:
    """One page of programs (without their points)."""
    total, programs = storage.programs(limit, offset)
    return ProgramList(
        total=total,
        programs=[
            ProgramSummary(id=p.id, name=p.name, dof=p.dof, speed=p.speed, created_at=p.created_at)
            for p in programs
        ],
    )


@router.get("/{program_id}", summary="A program with its points", responses=RESPONSES)
def get_program(program_id: ProgramId, storage: StorageDep) -> Program:
    """The program, its limits and its taught points in order."""
    return program_model(_program(storage, program_id))


@router.delete("/{program_id}", status_code=204, summary="Delete a program", responses=RESPONSES)
def delete_program(program_id: ProgramId, storage: StorageDep) -> Response:
    """Delete the program and all its points."""
    if not storage.delete_program(program_id):
        raise NotFound("program", program_id)
    return Response(status_code=204)


@router.post(
    "/{program_id}/points",
    status_code=201,
    summary="Record a taught point",
    responses=RESPONSES,
)
def add_point(
    request: Request,
    program_id: ProgramId,
    body: Annotated[PointCreate, Body(openapi_examples=POINT_EXAMPLES)],
    storage: StorageDep,
) -> ProgramPoint:
    """Append joint positions (and an optional speed for the move there) to the program.

    With an `Idempotency-Key` used before in this program, the earlier point is
    answered and nothing is appended (a client's retry is safe).
    """
    check_point(_program(storage, program_id), body)
    try:
        point = storage.add_point(
            program_id,
            body.positions,
            body.speed,
            MAX_WAYPOINTS,
            idempotency_key(request),
            dwell=body.dwell,
        )
    except OverflowError:
        raise TooLarge(
            f"program {program_id!r} already holds {MAX_WAYPOINTS} points, the cap "
            "(the most waypoints of one trajectory)",
            loc=("path", "program_id"),
            extras={"limit": MAX_WAYPOINTS},
        ) from None
    if point is None:  # deleted meanwhile
        raise NotFound("program", program_id)
    return point_model(point)


@router.post(
    "/{program_id}/replay",
    summary="Replay a program as a trajectory (the body of POST /v1/trajectories)",
    response_model=TrajectoryResponse,
    responses={**RESPONSES, 503: {"model": Problem, "description": "Overloaded"}},
)
async def replay_program(
    request: Request,
    program_id: ProgramId,
    storage: StorageDep,
    body: Annotated[ReplayRequest | None, Body(openapi_examples=REPLAY_EXAMPLES)] = None,
    store: StoreQuery = False,
) -> Response:
    """Plan through the taught points; durations come from the taught speeds.

    Without a body: `cubic` with heuristic via velocities, starting at t = 0.
    """
    program = await run_in_threadpool(_program, storage, program_id)
    settings = request.app.state.settings
    max_samples = sample_cap(settings)
    options = body or ReplayRequest()
    refuse_costly_trajectory(
        options.method,
        len(program.points),
        program.dof,
        objective="jerk",
        limited=program.limits is not None,
        budget=settings.solve_timeout,
        work_per_second=settings.max_work_per_second,
    )
    answer = await request.app.state.pool.run(
        replay, program, options, max_samples, settings.solve_timeout
    )
    return await answer_response(await keep_if_asked(request, answer, store))


@router.post(
    "/{program_id}/recording",
    status_code=201,
    summary="Teach by demonstration: store a smooth motion through timestamped readings",
    response_model=RecordingResponse,
    responses={**RESPONSES, 503: {"model": Problem, "description": "Overloaded"}},
)
async def record_program(
    request: Request,
    program_id: ProgramId,
    storage: StorageDep,
    body: Annotated[RecordingRequest, Body(openapi_examples=RECORDING_EXAMPLES)],
) -> Response:
    """A C2 cubic spline within `tolerance` of every reading, stored as a trajectory.

    The answer's `id` works with `GET /v1/trajectories/{id}`, its `/table` and
    its `/stream`, like any stored trajectory.
    """
    program = await run_in_threadpool(_program, storage, program_id)
    max_samples = sample_cap(request.app.state.settings)
    answer = await request.app.state.pool.run(record, program, body, max_samples)
    new_id = await run_in_threadpool(storage.save_trajectory, plain_answer(answer))
    return await answer_response(answer.model_copy(update={"id": new_id}), status_code=201)
