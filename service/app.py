"""The FastAPI application factory.

``service.app:app`` is what ``make serve`` and the Docker image start. Routes
live in ``service/routes/``, one module per resource; each is included here.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI

from service.body_limit import BodyLimitMiddleware
from service.docs import install_docs
from service.errors import install_error_handlers
from service.guards import JsonBodyGuard
from service.metrics import MetricsMiddleware, ServiceMetrics
from service.pool import PlannerPool
from service.routes import (
    arm,
    cartesian,
    health,
    metrics,
    navigation,
    paths,
    pictures,
    plans,
    programs,
    robots,
    scenes,
    stored_trajectories,
    trajectories,
    viewer,
)
from service.settings import Settings, get_settings
from service.stored import storage_lifespan
from solvers.kernels import start_warm_up

__all__ = ["app", "create_app"]

DESCRIPTION = """
Optimization-based robot motion planning. Every motion answer carries a
**certificate** (`verification`): every boundary condition, continuity
condition, limit and clearance checked again from the returned answer.
Errors are RFC 9457 `application/problem+json` documents.
"""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Start compiling the numba kernels in the background, then open the storage."""
    app.state.warm_up = start_warm_up()
    async with storage_lifespan(app):
        yield


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application with its routers, error handlers and planner pool."""
    settings = settings or get_settings()
    app = FastAPI(
        title="waypath",
        version="0.1.0",
        description=DESCRIPTION,
        lifespan=lifespan,
        docs_url=None,  # service/docs.py serves /docs and /redoc from local assets
        redoc_url=None,
    )
    app.add_middleware(BodyLimitMiddleware, max_body_bytes=settings.max_body_bytes)
    app.state.settings = settings
    app.state.pool = PlannerPool(settings.max_concurrent_solves, settings.queue_timeout)
    app.state.metrics = ServiceMetrics(app.state.pool)
    install_error_handlers(app)
    app.add_middleware(JsonBodyGuard)
    app.add_middleware(MetricsMiddleware, metrics=app.state.metrics)  # outermost: sees all
    app.include_router(health.router)
    app.include_router(metrics.router)
    app.include_router(cartesian.router)
    app.include_router(trajectories.router)
    app.include_router(stored_trajectories.router)
    app.include_router(programs.router)
    app.include_router(paths.router)
    app.include_router(plans.router)
    app.include_router(arm.router)
    app.include_router(scenes.router)
    app.include_router(robots.router)
    app.include_router(navigation.router)
    app.include_router(pictures.router)
    app.include_router(viewer.router)
    install_docs(app)
    return app


app = create_app()
