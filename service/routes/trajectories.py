"""``POST /v1/trajectories``: joint-space trajectories with a certificate."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from schemas.trajectories import TrajectoryRequest, TrajectoryResponse
from service.adapters.trajectories import plan_request
from service.answers import answer_response, sample_cap
from service.costs import refuse_costly_trajectory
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
    answer = await request.app.state.pool.run(
        plan_request, body, sample_cap(settings), settings.solve_timeout
    )
    # the limits are kept with a stored answer: a retarget of it defaults to them
    keep = None if body.limits is None else {"limits": body.limits.model_dump(exclude_none=True)}
    return await answer_response(await keep_if_asked(request, answer, store, keep))
