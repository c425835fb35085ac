"""``POST /v1/trajectories``: joint-space trajectories with a certificate."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request

from schemas._base import Problem
from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from schemas.trajectories import TrajectoryRequest, TrajectoryResponse
from service.adapters.trajectories import plan_request
from service.stored import StoreQuery, keep_if_asked

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["trajectories"])

PROBLEM_RESPONSES: dict[int | str, dict[str, object]] = {
    413: {"model": Problem, "description": "A size cap was exceeded"},
    422: {"model": Problem, "description": "Invalid input, infeasible request or failed check"},
    503: {"model": Problem, "description": "Overloaded"},
}


@router.post(
    "/trajectories",
    summary="Plan a joint-space trajectory",
    responses=PROBLEM_RESPONSES,
)
async def create_trajectory(
    request: Request,
    body: Annotated[TrajectoryRequest, Body(openapi_examples=TRAJECTORY_EXAMPLES)],
    store: StoreQuery = False,
) -> TrajectoryResponse:
    """Plan with the requested method; the answer's certificate is recomputed from it."""
    settings = request.app.state.settings
    answer = await request.app.state.pool.run(plan_request, body, settings.max_samples)
    return await keep_if_asked(request, answer, store)
