"""``GET /v1/robots`` (the presets) and ``POST /v1/robots/fk`` (where joints and shapes are)."""

from __future__ import annotations

import functools
from typing import Annotated

from fastapi import APIRouter, Body, Request

from schemas.arm import RobotsResponse
from schemas.examples.poses import FK_EXAMPLES
from schemas.poses import RobotPosesRequest, RobotPosesResponse
from service.adapters.arm import robots_listing
from service.adapters.poses import robot_poses
from service.errors import PROBLEM_RESPONSES

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["robot arms"])


@functools.cache
def _listing() -> RobotsResponse:
    return robots_listing()


@router.get("/robots", summary="List the preset robots")
async def list_robots() -> RobotsResponse:
    """Name, joint names, limits and collision model size of every preset."""
    return _listing()


@router.post(
    "/robots/fk",
    summary="Joint-frame origins and collision-shape poses of configurations or a trajectory",
    responses=PROBLEM_RESPONSES,
)
async def robot_fk(
    request: Request,
    body: Annotated[RobotPosesRequest, Body(openapi_examples=FK_EXAMPLES)],
) -> RobotPosesResponse:
    """Forward kinematics for drawing.

    Per configuration (given, or sampled from a trajectory body) the joint-frame
    origins (base first, hand last) and, for a robot with a collision model (URDF,
    `panda`, `ur5e`), every shape's pose; the scene's objects in the same terms.
    Configurations are not checked against joint limits.
    """
    answer: RobotPosesResponse = await request.app.state.pool.run_in_thread(robot_poses, body)
    return answer
