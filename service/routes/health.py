"""Liveness, readiness and the list of solver back-ends."""

from __future__ import annotations

from fastapi import APIRouter, Request

from schemas.service import Health, SolverInfo, SolverList
from solvers.backends import available_backends

__all__ = ["router"]

router = APIRouter(tags=["service"])


@router.get("/livez", summary="Liveness: the process answers")
async def livez() -> Health:
    """Answer as long as the event loop runs."""
    return Health(status="ok")


@router.get("/readyz", summary="Readiness: the solver back-ends import")
async def readyz(request: Request) -> Health:
    """Ready when the required back-ends are importable."""
    missing = [b.name for b in available_backends() if b.required and not b.available]
    return Health(status="ok" if not missing else "degraded", missing=missing)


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
