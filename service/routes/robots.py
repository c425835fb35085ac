"""``GET /v1/robots``: the preset robots, their joints, limits and collision models."""

from __future__ import annotations

import functools

from fastapi import APIRouter

from schemas.arm import RobotsResponse
from service.adapters.arm import robots_listing

__all__ = ["router"]

router = APIRouter(prefix="/v1", tags=["robot arms"])


@functools.cache
def _listing() -> RobotsResponse:
    return robots_listing()


@router.get("/robots", summary="List the preset robots")
async def list_robots() -> RobotsResponse:
    """Name, joint names, limits and collision model size of every preset."""
    return _listing()
