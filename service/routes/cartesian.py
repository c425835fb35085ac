"""``POST /v1/trajectories/cartesian`` and ``POST /v1/trajectories/track``: robot arms."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request

from schemas.cartesian import CartesianRequest, CartesianResponse, TrackRequest, TrackResponse
from schemas.examples.cartesian import CARTESIAN_EXAMPLES, TRACK_EXAMPLES
from service.adapters.cartesian import plan_cartesian_request, plan_track_request
from service.errors import PROBLEM_RESPONSES
from service.stored import StoreQuery, keep_if_asked

__all__ = ["router"]

router = APIRouter(prefix="/v1/trajectories", tags=["robot arms"])


@router.post(
    "/cartesian",
    summary="Move a robot's hand on a straight line",
    responses=PROBLEM_RESPONSES,
)
async def cartesian_trajectory(
    request: Request,
    body: Annotated[CartesianRequest, Body(openapi_examples=CARTESIAN_EXAMPLES)],
    store: StoreQuery = False,
) -> CartesianResponse:
    """Straight line in Cartesian space: IK at via points, timed in joint space, certified by FK."""
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_cartesian_request, body, settings.max_samples, settings.solve_timeout
    )
    return await keep_if_asked(request, answer, store)


@router.post(
    "/track",
    summary="Meet a part on a conveyor and follow it",
    responses=PROBLEM_RESPONSES,
)
async def track_trajectory(
    request: Request,
    body: Annotated[TrackRequest, Body(openapi_examples=TRACK_EXAMPLES)],
    store: StoreQuery = False,
) -> TrackResponse:
    """Earliest feasible meeting, quintic approach, tracking through IK knots; certified by FK."""
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(
        plan_track_request, body, settings.max_samples, settings.solve_timeout
    )
    return await keep_if_asked(request, answer, store)
