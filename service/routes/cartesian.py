"""``POST /v1/trajectories/cartesian`` and ``POST /v1/trajectories/track``: robot arms."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request, Response

from schemas.cartesian import CartesianRequest, CartesianResponse, TrackRequest, TrackResponse
from schemas.examples.cartesian import CARTESIAN_EXAMPLES, TRACK_EXAMPLES
from service.adapters.cartesian import plan_cartesian_request, plan_track_request
from service.answers import answer_response, sample_cap
from service.errors import PROBLEM_RESPONSES
from service.stored import StoreQuery, keep_if_asked
from service.timing import TimedRoute

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["robot arms"], route_class=TimedRoute)


@router.post(
    "/cartesian",
    summary="Move a robot's hand on a straight line",
    response_model=CartesianResponse,
    responses=PROBLEM_RESPONSES,
)
async def cartesian_trajectory(
    request: Request,
    body: Annotated[CartesianRequest, Body(openapi_examples=CARTESIAN_EXAMPLES)],
    store: StoreQuery = False,
) -> Response:
    """Straight line in Cartesian space: IK at via points, timed in joint space, certified by FK."""
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_cartesian_request, body, sample_cap(settings), settings.solve_timeout
    )
    return await answer_response(await keep_if_asked(request, answer, store))


@router.post(
    "/track",
    summary="Meet a part on a conveyor and follow it",
    response_model=TrackResponse,
    responses=PROBLEM_RESPONSES,
)
async def track_trajectory(
    request: Request,
    body: Annotated[TrackRequest, Body(openapi_examples=TRACK_EXAMPLES)],
    store: StoreQuery = False,
) -> Response:
    """Earliest feasible meeting, quintic approach, tracking through IK knots; certified by FK."""
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_track_request, body, sample_cap(settings), settings.solve_timeout
    )
    return await answer_response(await keep_if_asked(request, answer, store))
