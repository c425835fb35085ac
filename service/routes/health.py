"""Liveness, readiness and the list of solver back-ends."""

from __future__ import annotations

from fastapi import APIRouter, Request, Response

from schemas.service import Health, SolverInfo, SolverList
from solvers.backends import available_backends

__all__ = ["router"]

router = APIRouter(tags=["service"])


@router.get("/livez", summary="Liveness: the process answers")
async def livez() -> Health:
    """Answer as long as the event loop runs."""
    return Health(status="ok")


@router.get(
    "/readyz",
    summary="Readiness: the planner processes are warm and the solver back-ends import",
    responses={503: {"model": Health, "description": "Starting (workers warming) or degraded"}},
)
async def readyz(request: Request, response: Response) -> Health:
    """Ready (200) when every planner worker has answered and the required back-ends import."""
    missing = [b.name for b in available_backends() if b.required and not b.available]
    if missing:
        response.status_code = 503
        return Health(status="degraded", missing=missing)
    if not request.app.state.pool.ready:
        response.status_code = 503
        return Health(status="starting")
    return Health(status="ok")


@router.get("/v1/solvers", summary="Solver back-ends present and their versions")
async def solvers() -> SolverList:
    """List every back-end with its version, or why it is missing."""
    return SolverList(
        solvers=[
            SolverInfo(
                name=b.name,
                available=b.available,
                version=b.version,
                role=b.role,
                required=b.required,
            )
            for b in available_backends()
        ]
    )
