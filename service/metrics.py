"""Prometheus metrics of one application (``GET /metrics``), right with several workers.

Requests are counted and timed by route *template* (``/v1/programs/{program_id}``,
never the raw path; unmatched paths share the label ``unmatched``), method and
status, so the number of series stays bounded whatever clients send. The
planner pool's running and waiting calls and its slots, planner failures by
problem type and open setpoint streams are there too.

With ``PROMETHEUS_MULTIPROC_DIR`` set (an empty directory, made before the
server starts), prometheus_client keeps every value in files there, and a
scrape of any worker of ``uvicorn --workers N`` reads them all: counts are the
host's, gauges the sum over the live workers. Without it, each application
has its own registry (several apps in one process never collide). Across
hosts (replicas), scrape each replica and sum in Prometheus.
"""

from __future__ import annotations

import os
import time
from collections.abc import AsyncIterator

from prometheus_client import CollectorRegistry, Counter, Gauge, Histogram, multiprocess
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.logs import request_log
from service.pool import PlannerPool

__all__ = [
    "LATENCY_BUCKETS",
    "MetricsMiddleware",
    "ServiceMetrics",
    "mark_worker_dead",
    "multiprocess_dir",
]

#: Request latency buckets [s]: from a health check to a long solve.
LATENCY_BUCKETS = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30)


def multiprocess_dir() -> str | None:
    """The multiprocess directory, when prometheus_client's multiprocess mode is on."""
    return os.environ.get("PROMETHEUS_MULTIPROC_DIR") or None


class ServiceMetrics:
    """The metric families of one application."""

    def __init__(self, pool: PlannerPool) -> None:
        self.registry = CollectorRegistry()
        self.requests = Counter(
            "waypath_http_requests",
            "HTTP requests answered, by method, route template and status",
            ["method", "route", "status"],
            registry=self.registry,
        )
        self.latency = Histogram(
            "waypath_http_request_duration_seconds",
            "Time from the request to the end of its answer [s], by route template and status",
            ["method", "route", "status"],
            buckets=LATENCY_BUCKETS,
            registry=self.registry,
        )
        self.failures = Counter(
            "waypath_solver_failures",
            "Requests that ended in a problem raised by a planner or an adapter, by problem type",
            ["type"],
            registry=self.registry,
        )
        self.streams = self._gauge("waypath_streams_active", "Setpoint streams being sent")
        pool.running_gauge = self._gauge("waypath_planner_in_flight", "Planner calls running now")
        pool.waiting_gauge = self._gauge(
            "waypath_planner_queued", "Planner calls waiting for a free slot"
        )
        self._gauge("waypath_planner_slots", "Planner calls allowed at once").set(
            pool.max_concurrent
        )

    def _gauge(self, name: str, documentation: str) -> Gauge:
        return Gauge(name, documentation, registry=self.registry, multiprocess_mode="livesum")

    def exposition_registry(self) -> CollectorRegistry:
        """What a scrape reads: every worker's files in multiprocess mode, else this app's."""
        if multiprocess_dir() is None:
            return self.registry
        registry = CollectorRegistry()
        multiprocess.MultiProcessCollector(registry)
        return registry

    def solver_failure(self, problem_type: str) -> None:
        """Count one planner failure of ``problem_type`` (a problem slug)."""
        self.failures.labels(type=problem_type).inc()

    async def track_stream(self, events: AsyncIterator[str]) -> AsyncIterator[str]:
        """Pass ``events`` through, counting the stream as active until it ends or is cut."""
        self.streams.inc()
        try:
            async for event in events:
                yield event
        finally:
            self.streams.dec()


def mark_worker_dead() -> None:
    """Drop this process's live gauges from the multiprocess files (at shutdown)."""
    if multiprocess_dir() is not None:
        multiprocess.mark_process_dead(os.getpid())


def _route_template(scope: Scope) -> str:
    route = scope.get("route")
    path = getattr(route, "path", None)
    return path if isinstance(path, str) else "unmatched"


class MetricsMiddleware:
    """Pure ASGI middleware: count, time and log every HTTP request by route template."""

    def __init__(self, app: ASGIApp, metrics: ServiceMetrics) -> None:
        self.app = app
        self.metrics = metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request and record it, even when the answer fails half-way."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start = time.perf_counter()
        status = 500

        async def send_and_note(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = int(message["status"])
            await send(message)

        with request_log(scope) as write_log:
            try:
                await self.app(scope, receive, send_and_note)
            finally:
                labels = {
                    "method": str(scope.get("method", "")),
                    "route": _route_template(scope),
                    "status": str(status),
                }
                self.metrics.requests.labels(**labels).inc()
                self.metrics.latency.labels(**labels).observe(time.perf_counter() - start)
                write_log(status)
