"""The planner pool's place in the app: start-up, readiness, shutdown and its 500s.

The lifespan starts the worker processes and warms them in the background
(the first start on a machine compiles the numba kernels, about 20 s a
module), so ``/livez`` answers at once while ``/readyz`` says ``starting``
until every worker has answered. A worker that died under a call, or a
planner that raised something unexpected, becomes one 500 ``internal``
problem naming the request id, and one log line.
"""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI, Request

from service.errors import ProblemResponse, problem
from service.logs import get_logger
from service.pool import PlannerPool, WorkerDied
from service.request_id import current_request_id
from service.settings import Settings
from service.worker import PlannerError

__all__ = ["install_pool_error_handlers", "make_pool", "pool_lifespan"]

log = get_logger("waypath.pool")


def make_pool(settings: Settings) -> PlannerPool:
    """The pool the settings describe (not started)."""
    return PlannerPool(
        settings.planner_workers,
        settings.queue_timeout,
        settings.solve_timeout,
        memory_mb=settings.worker_memory_mb,
        grace=settings.deadline_grace,
    )


@asynccontextmanager
async def pool_lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Start and warm the pool in the background; drain and stop it on shutdown."""
    pool: PlannerPool = app.state.pool
    pool.start()
    warming = asyncio.ensure_future(pool.warm())
    app.state.pool_warming = warming
    try:
        yield
    finally:
        warming.cancel()
        await asyncio.to_thread(pool.close, app.state.settings.drain_timeout)


def _internal(detail: str, extras: dict[str, object]) -> ProblemResponse:
    request_id = current_request_id()
    text = f"{detail} (request id {request_id})" if request_id else detail
    return problem("internal", 500, "Internal error", text, extras=extras)


def install_pool_error_handlers(app: FastAPI) -> None:
    """Register the answers for a dead worker and an unexpected planner exception."""

    @app.exception_handler(WorkerDied)
    async def _died(request: Request, exc: WorkerDied) -> ProblemResponse:
        log.error("planner-died", detail=exc.detail, exit_code=exc.exitcode)
        return _internal(exc.detail, {"exit_code": exc.exitcode})

    @app.exception_handler(PlannerError)
    async def _raised(request: Request, exc: PlannerError) -> ProblemResponse:
        log.error("planner-raised", kind=exc.kind, message=exc.message, trace=exc.trace)
        return _internal("the planner failed unexpectedly", {})
