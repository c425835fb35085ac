"""``POST /v1/scenes/check``: configurations or a trajectory against a scene."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Body, Request

from schemas.arm import SceneCheckRequest, SceneCheckResponse
from schemas.examples.arm import SCENE_CHECK_EXAMPLES
from service.adapters.arm import check_scene_request
from service.routes.trajectories import PROBLEM_RESPONSES

__all__ = ["router"]

router = APIRouter(prefix="/v1/scenes", tags=["robot arms"])


@router.post(
    "/check",
    summary="Check configurations or a trajectory against a scene",
    responses=PROBLEM_RESPONSES,
)
async def check_scene(
    request: Request,
    body: Annotated[SceneCheckRequest, Body(openapi_examples=SCENE_CHECK_EXAMPLES)],
) -> SceneCheckResponse:
    """Colliding pairs and per-link signed distances; for a trajectory, the proven bound."""
    answer: SceneCheckResponse = await request.app.state.pool.run(
        check_scene_request, body, request.app.state.settings.solve_timeout
    )
    return answer
