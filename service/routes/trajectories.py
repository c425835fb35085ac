"""``POST /v1/trajectories``: joint-space trajectories with a certificate."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Body, Request, Response

from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from schemas.trajectories import TrajectoryRequest, TrajectoryResponse
from service.adapters.trajectories import plan_request
from service.answers import answer_response, prepared_response, sample_cap
from service.costs import refuse_costly_trajectory, runs_inline
from service.errors import PROBLEM_RESPONSES
from service.method_docs import method_examples, method_table
from service.stored import StoreQuery, keep_if_asked
from service.timing import TimedRoute
from solvers.trajectory import COMMON_FIELDS, TRAJECTORY_METHODS

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["trajectories"], route_class=TimedRoute)

#: The request body's OpenAPI: per-method fields and examples, from the registry.
TRAJECTORY_BODY = Body(
    description=method_table(TRAJECTORY_METHODS, COMMON_FIELDS),
    openapi_examples=method_examples(TRAJECTORY_EXAMPLES, TRAJECTORY_METHODS),
)


@router.post(
    "/trajectories",
    summary="Plan a joint-space trajectory",
    response_model=TrajectoryResponse,
    responses=PROBLEM_RESPONSES,
)
async def create_trajectory(
    request: Request,
    body: Annotated[TrajectoryRequest, TRAJECTORY_BODY],
    store: StoreQuery = False,
) -> Response:
    """Plan with the requested method; the answer's certificate is recomputed from it."""
    settings = request.app.state.settings
    refuse_costly_trajectory(
        body.method,
        len(body.waypoints),
        len(body.waypoints[0]),
        objective="snap" if body.min_snap else body.objective.removeprefix("min_"),
        limited=body.limits is not None,
        budget=settings.solve_timeout,
        work_per_second=settings.max_work_per_second,
    )
    pool = request.app.state.pool
    if _inline(body, settings.inline_max_numbers):  # a closed form: no hop
        answer = pool.run_inline(plan_request, body, sample_cap(settings), settings.solve_timeout)
        return await answer_response(await keep_if_asked(request, answer, store, _kept(body)))
    if not store:  # the answer is written in the planner process
        return await prepared_response(
            pool, plan_request, body, sample_cap(settings), settings.solve_timeout
        )
    answer = await pool.run(plan_request, body, sample_cap(settings), settings.solve_timeout)
    return await answer_response(await keep_if_asked(request, answer, store, _kept(body)))


def _kept(body: TrajectoryRequest) -> dict[str, Any] | None:
    """What a stored answer keeps of its request: the limits a retarget defaults to."""
    return None if body.limits is None else {"limits": body.limits.model_dump(exclude_none=True)}


def _inline(body: TrajectoryRequest, max_numbers: int) -> bool:
    """Whether ``body`` is a closed form small enough to plan here (``runs_inline``)."""
    if body.robot is not None:  # a robot model (Cartesian via velocities) is not a closed form
        return False
    span: float | None = None
    if body.times is not None:
        span = body.times[-1] - body.times[0]
    elif body.durations is not None:
        span = sum(body.durations)
    dof = len(body.waypoints[0])
    return runs_inline(body.method, len(body.waypoints), dof, span, body.sample_rate, max_numbers)
