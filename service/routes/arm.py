"""``POST /v1/plans/arm``: collision-free, time-optimal arm motion with a clearance proof."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from schemas.arm import ArmPlanRequest, ArmPlanResponse
from schemas.examples.arm import ARM_PLAN_EXAMPLES
from service.adapters.arm import plan_arm_request
from service.answers import answer_response, sample_cap
from service.costs import refuse_costly_arm
from service.routes.trajectories import PROBLEM_RESPONSES
from service.stored import StoreQuery, keep_if_asked
from service.timing import TimedRoute

__all__ = ["router"]

router = APIRouter(prefix="/v1/plans", tags=["robot arms"], route_class=TimedRoute)


@router.post(
    "/arm",
    summary="Plan a collision-free arm motion among obstacles",
    response_model=ArmPlanResponse,
    responses=PROBLEM_RESPONSES,
)
async def plan_arm_motion(
    request: Request,
    body: Annotated[ArmPlanRequest, Body(openapi_examples=ARM_PLAN_EXAMPLES)],
    store: StoreQuery = False,
) -> Response:
    """Sequential convex optimization over joint waypoints, timed, with proven clearance."""
    settings = request.app.state.settings
    refuse_costly_arm(body, settings.solve_timeout, settings.max_work_per_second)
    answer = await request.app.state.pool.run(
        plan_arm_request, body, sample_cap(settings), settings.solve_timeout
    )
    return await answer_response(await keep_if_asked(request, answer, store))
