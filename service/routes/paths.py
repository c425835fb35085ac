"""``POST /v1/paths``: collision-free paths in the plane, each verified."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from schemas.examples.paths import PATH_EXAMPLES
from schemas.paths import PathRequest, PathResponse
from service.adapters.paths import documented_examples, methods_description, plan_request
from service.answers import prepared_response
from service.costs import refuse_costly_path
from service.errors import PROBLEM_RESPONSES
from service.timing import TimedRoute

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["paths"], route_class=TimedRoute)


@router.post(
    "/paths",
    summary="Plan a collision-free path in the plane",
    response_model=PathResponse,
    description=methods_description(
        "Plan with the requested method; the path is checked again with the robot's real shape."
    ),
    responses=PROBLEM_RESPONSES,
)
async def create_path(
    request: Request,
    body: Annotated[PathRequest, Body(openapi_examples=documented_examples(PATH_EXAMPLES))],
) -> Response:
    """Plan with the requested method; the path is checked again with the robot's real shape."""
    settings = request.app.state.settings
    refuse_costly_path(body, settings.solve_timeout, settings.max_work_per_second)
    return await prepared_response(request.app.state.pool, plan_request, body, settings)
