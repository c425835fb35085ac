"""``POST /v1/plans``: path, smoothing and timing in one call, with one certificate."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request

from schemas.examples.plans import PLAN_EXAMPLES
from schemas.plans import PlanRequest, PlanResponse
from service.adapters.paths import documented_examples, methods_description
from service.adapters.plans import plan_request
from service.errors import PROBLEM_RESPONSES

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["plans"])


@router.post(
    "/plans",
    summary="Plan a path, smooth it and time it",
    description=methods_description(
        "Search, smooth (QP), time onto the limits; the certificate covers the continuous motion."
    ),
    responses=PROBLEM_RESPONSES,
)
async def create_plan(
    request: Request,
    body: Annotated[PlanRequest, Body(openapi_examples=documented_examples(PLAN_EXAMPLES))],
) -> PlanResponse:
    """Search, smooth (QP), time onto the limits; the certificate covers the continuous motion."""
    settings = request.app.state.settings
    return await request.app.state.pool.run(plan_request, body, settings)
