"""Test-only planners that misbehave, mounted only with ``WAYPATH_TEST_FAULTS=true``.

``POST /v1/_faults/{kind}`` runs :func:`service.worker.fault` in the planner
pool like any planning call: ``sleep`` past the deadline (``time_budget``),
``exit`` (``os._exit``), ``segfault``, ``memory`` (allocate ``megabytes``),
``raise``. The fault tests use it to check that the pool kills, replaces and
answers; a production service never mounts it.
"""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Query, Request

from service.worker import Budget, FaultKind, fault

__all__ = ["router"]

router = APIRouter(prefix="/v1/_faults", tags=["test faults"], include_in_schema=False)


@router.post("/{kind}")
async def misbehave(
    request: Request,
    kind: FaultKind,
    seconds: Annotated[float, Query(ge=0, le=600)] = 0.0,
    megabytes: Annotated[int, Query(ge=0, le=65536)] = 0,
    time_budget: Annotated[float | None, Query(gt=0, le=600)] = None,
) -> dict[str, Any]:
    """Run the fault planner in a worker."""
    pool = request.app.state.pool
    return await pool.run(fault, kind, seconds, megabytes, Budget(time_budget))
