"""The FastAPI application factory.

``service.app:app`` is what ``make serve`` and the Docker image start. Routes
live in ``service/routes/``, one module per resource; each is included here.
"""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware

from service.auth import AuthMiddleware, bind_host, check_start_up, is_loopback, load_keys
from service.body_limit import BodyLimitMiddleware
from service.docs import install_docs
from service.errors import install_error_handlers
from service.failsafe import FailsafeMiddleware
from service.guards import LOOPBACK_NAMES, SECURITY_HEADERS, HostGuard, JsonBodyGuard
from service.logs import configure_logging
from service.metrics import MetricsMiddleware, ServiceMetrics, mark_worker_dead
from service.planners import install_pool_error_handlers, make_pool, pool_lifespan
from service.request_id import RequestIdMiddleware
from service.routes import (
    arm,
    cartesian,
    faults,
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
    trajectory_store,
    viewer,
)
from service.settings import Settings, get_settings
from service.stored import storage_lifespan
from service.timing import TimingMiddleware

__all__ = ["app", "create_app"]

DESCRIPTION = """
Optimization-based robot motion planning. Every motion answer carries a
**certificate** (`verification`): every boundary condition, continuity
condition, limit and clearance checked again from the returned answer.
Errors are RFC 9457 `application/problem+json` documents.
"""


@asynccontextmanager
async def lifespan(app: FastAPI) -> AsyncIterator[None]:
    """Check the key rule, start the planner processes (warming), then open the storage."""
    check_start_up(app.state.settings, app.state.api_keys)
    try:
        async with pool_lifespan(app), storage_lifespan(app):
            yield
    finally:
        mark_worker_dead()


def host_allow_list(settings: Settings) -> list[str]:
    """The ``Host`` values to accept: the setting, loopback names on loopback, else any."""
    if settings.allowed_hosts:
        return list(settings.allowed_hosts)
    host = bind_host(settings)
    if host is not None and is_loopback(host):
        return list(LOOPBACK_NAMES)
    return []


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
    configure_logging(settings.log_level)
    app.state.settings = settings
    app.state.pool = make_pool(settings)
    app.state.metrics = ServiceMetrics(app.state.pool)
    app.state.api_keys = load_keys(settings)
    install_error_handlers(app)
    install_pool_error_handlers(app)
    # middleware: the first added is the innermost
    app.add_middleware(FailsafeMiddleware)  # the one place an unhandled error ends
    app.add_middleware(
        JsonBodyGuard,
        max_depth=settings.max_json_depth,
        body_timeout=settings.body_timeout,
        max_body_bytes=settings.max_body_bytes,
    )
    app.add_middleware(BodyLimitMiddleware, max_body_bytes=settings.max_body_bytes)
    app.add_middleware(
        AuthMiddleware, keys=app.state.api_keys, open_beyond_loopback=settings.auth == "none"
    )
    allowed_hosts = host_allow_list(settings)
    if allowed_hosts:
        app.add_middleware(HostGuard, allowed=allowed_hosts)
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=settings.cors_origins,
            allow_methods=["GET", "POST", "DELETE", "OPTIONS"],
            allow_headers=[
                "Authorization",
                "X-API-Key",
                "Content-Type",
                "Idempotency-Key",
                "X-Request-ID",
            ],
            expose_headers=["X-Request-ID", "Retry-After"],
        )
    app.add_middleware(MetricsMiddleware, metrics=app.state.metrics)
    app.add_middleware(TimingMiddleware)  # Server-Timing; outside metrics: its log sees `send`
    # outermost: every answer carries its id and the security headers
    app.add_middleware(RequestIdMiddleware, headers=SECURITY_HEADERS)
    app.include_router(health.router)
    app.include_router(metrics.router)
    app.include_router(cartesian.router)
    app.include_router(trajectories.router)
    app.include_router(stored_trajectories.router)
    app.include_router(trajectory_store.router)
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
    if settings.test_faults:
        app.include_router(faults.router)
    return app


app = create_app()
