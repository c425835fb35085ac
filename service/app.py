"""The FastAPI application factory.

``service.app:app`` is what ``make serve`` and the Docker image start. Routes
live in ``service/routes/``, one module per resource; each is included here.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI

from service.body_limit import BodyLimitMiddleware
from service.errors import install_error_handlers
from service.failsafe import FailsafeMiddleware
from service.guards import JsonBodyGuard
from service.logs import configure_logging
from service.metrics import MetricsMiddleware, ServiceMetrics, mark_worker_dead
from service.planners import install_pool_error_handlers, make_pool, pool_lifespan
from service.request_id import RequestIdMiddleware
from service.routes import (
    cartesian,
    faults,
    health,
    metrics,
    paths,
    plans,
    programs,
    stored_trajectories,
    trajectories,
    trajectory_store,
)
from service.settings import Settings, get_settings
from service.stored import storage_lifespan

__all__ = ["app", "create_app"]

DESCRIPTION = """
Optimization-based robot motion planning. Every motion answer carries a
**certificate** (`verification`): every boundary condition, continuity
condition, limit and clearance checked again from the returned answer.
Errors are RFC 9457 `application/problem+json` documents.
"""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Start the planner processes (warming in the background), then open the storage."""
    try:
        async with pool_lifespan(app), storage_lifespan(app):
            yield
    finally:
        mark_worker_dead()


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application with its routers, error handlers and planner pool."""
    settings = settings or get_settings()
    app = FastAPI(
        title="waypath",
        version="0.1.0",
        description=DESCRIPTION,
        lifespan=lifespan,
    )
    configure_logging(settings.log_level)
    app.add_middleware(FailsafeMiddleware)  # innermost: the one place an unhandled error ends
    app.add_middleware(BodyLimitMiddleware, max_body_bytes=settings.max_body_bytes)
    app.state.settings = settings
    app.state.pool = make_pool(settings)
    app.state.metrics = ServiceMetrics(app.state.pool)
    install_error_handlers(app)
    install_pool_error_handlers(app)
    app.add_middleware(JsonBodyGuard)
    app.add_middleware(MetricsMiddleware, metrics=app.state.metrics)
    app.add_middleware(RequestIdMiddleware)  # outermost: every answer carries the id
    app.include_router(health.router)
    app.include_router(metrics.router)
    app.include_router(cartesian.router)
    app.include_router(trajectories.router)
    app.include_router(stored_trajectories.router)
    app.include_router(trajectory_store.router)
    app.include_router(programs.router)
    app.include_router(paths.router)
    app.include_router(plans.router)
    if settings.test_faults:
        app.include_router(faults.router)
    return app


app = create_app()
