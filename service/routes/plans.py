"""``POST /v1/plans``: path, smoothing and timing in one call, with one certificate."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from schemas.examples.plans import PLAN_EXAMPLES
from schemas.plans import PlanRequest, PlanResponse
from service.adapters.paths import documented_examples, methods_description
from service.adapters.plans import plan_request
from service.answers import answer_response, prepared_response
from service.costs import refuse_costly_path
from service.errors import PROBLEM_RESPONSES
from service.stored import StoreQuery, keep_if_asked
from service.timing import TimedRoute

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["plans"], route_class=TimedRoute)


@router.post(
    "/plans",
    summary="Plan a path, smooth it and time it",
    response_model=PlanResponse,
    description=methods_description(
        "Search, smooth (QP), time onto the limits; the certificate covers the continuous motion."
    ),
    responses=PROBLEM_RESPONSES,
)
async def create_plan(
    request: Request,
    body: Annotated[PlanRequest, Body(openapi_examples=documented_examples(PLAN_EXAMPLES))],
    store: StoreQuery = False,
) -> Response:
    """Search, smooth (QP), time onto the limits; the certificate covers the continuous motion.

    With `?store=true` the timed `trajectory` is stored: its `id` (also `trajectory.id`) serves
    `GET /v1/trajectories/{id}` and its table, stream and plot.
    """
    settings = request.app.state.settings
    refuse_costly_path(body, settings.solve_timeout, settings.max_work_per_second)
    if not store:  # the answer is written in the planner process
        return await prepared_response(request.app.state.pool, plan_request, body, settings)
    answer: PlanResponse = await request.app.state.pool.run(plan_request, body, settings)
    if store:
        trajectory = await keep_if_asked(request, answer.trajectory, store)
        answer = answer.model_copy(update={"trajectory": trajectory, "id": trajectory.id})
    return await answer_response(answer)
