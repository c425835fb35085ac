"""Where a request's time goes: per-phase timings in ``Server-Timing`` and the request log.

Phases, in the order a request meets them (each in milliseconds):

- ``receive``: from the first byte of the request to the route: reading the
  body and the guards in front of the route (size, JSON depth and duplicate
  keys, the API key);
- ``parse``: decoding the JSON body (FastAPI's ``request.json()``);
- ``validate``: the pydantic request model and the other parameters;
- ``queue``: waiting for a planner slot (:meth:`service.pool.PlannerPool.run`);
- ``plan``: the planner call in its worker process (planning, certificate,
  samples, the hop there and back);
- ``serialize``: writing the answer's JSON (:mod:`service.answers`);
- ``send``: from the answer's first byte to its last (log line only: the
  header has left by then).

:class:`TimingMiddleware` makes a fresh table for every HTTP request and adds
``Server-Timing: receive;dur=0.41, parse;dur=0.02, ...`` to the answer (with
``total``: the request's start to its answer's start); the request log line
carries the same table as ``phases_ms`` (:func:`current_phases`).
:class:`TimedRoute` is the ``route_class`` of the routers whose requests it
measures (``receive``, ``parse``, ``validate``).
"""

from __future__ import annotations

import inspect
import time
from collections.abc import Callable, Coroutine, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from functools import wraps
from typing import Any

from fastapi.routing import APIRoute
from starlette.datastructures import MutableHeaders
from starlette.requests import Request
from starlette.responses import Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

__all__ = [
    "SERVER_TIMING_HEADER",
    "TimedRoute",
    "TimingMiddleware",
    "current_phases",
    "parse_server_timing",
    "phase",
    "record",
]

SERVER_TIMING_HEADER = "Server-Timing"


class _Phases:
    """One request's phase durations [s], and the marks between them."""

    __slots__ = ("durations", "parsed_at", "routed_at", "started_at")

    def __init__(self) -> None:
        self.started_at = time.perf_counter()
        self.routed_at = self.started_at
        self.parsed_at: float | None = None
        self.durations: dict[str, float] = {}

    def add(self, name: str, seconds: float) -> None:
        self.durations[name] = self.durations.get(name, 0.0) + seconds

    def milliseconds(self) -> dict[str, float]:
        return {name: round(seconds * 1e3, 3) for name, seconds in self.durations.items()}


_current: ContextVar[_Phases | None] = ContextVar("waypath_phases", default=None)


def record(name: str, seconds: float) -> None:
    """Add ``seconds`` to phase ``name`` of the current request (nothing outside one)."""
    phases = _current.get()
    if phases is not None:
        phases.add(name, seconds)


@contextmanager
def phase(name: str) -> Iterator[None]:
    """Time the block as phase ``name`` of the current request (also when it raises)."""
    started = time.perf_counter()
    try:
        yield
    finally:
        record(name, time.perf_counter() - started)


def current_phases() -> dict[str, float]:
    """The current request's phases so far [ms] (empty outside a request)."""
    phases = _current.get()
    return {} if phases is None else phases.milliseconds()


def server_timing(durations: dict[str, float]) -> str:
    """The ``Server-Timing`` value of phase durations [ms]: ``name;dur=ms, ...``."""
    return ", ".join(f"{name};dur={ms:.3f}" for name, ms in durations.items())


def parse_server_timing(value: str) -> dict[str, float]:
    """The phase durations [ms] of a ``Server-Timing`` value (the inverse of the header above)."""
    phases = {}
    for item in value.split(","):
        name, _, duration = item.strip().partition(";dur=")
        phases[name] = float(duration)
    return phases


class TimingMiddleware:
    """Pure ASGI middleware: a phase table per HTTP request, sent as ``Server-Timing``.

    It sits outside the metrics middleware, so the request log line (written
    when the answer is complete) finds ``send`` in :func:`current_phases`.
    """

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request with a fresh phase table."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        phases = _Phases()
        token = _current.set(phases)
        answer_started = 0.0

        async def send_timed(message: Message) -> None:
            nonlocal answer_started
            if message["type"] == "http.response.start":
                answer_started = time.perf_counter()
                durations = phases.milliseconds()
                durations["total"] = round((answer_started - phases.started_at) * 1e3, 3)
                MutableHeaders(scope=message).append(SERVER_TIMING_HEADER, server_timing(durations))
            await send(message)
            if message["type"] == "http.response.body" and not message.get("more_body", False):
                phases.add("send", time.perf_counter() - answer_started)

        try:
            await self.app(scope, receive, send_timed)
        finally:
            _current.reset(token)


class _TimedRequest(Request):
    """A request whose JSON decoding counts as the ``parse`` phase."""

    async def json(self) -> Any:
        """Decode the body (read before: its reading is not parsing)."""
        await self.body()
        started = time.perf_counter()
        try:
            return await super().json()
        finally:
            now = time.perf_counter()
            record("parse", now - started)
            phases = _current.get()
            if phases is not None:
                phases.parsed_at = now


Endpoint = Callable[..., Any]


def _timed_endpoint(endpoint: Endpoint, is_coroutine: bool) -> Endpoint:
    """``endpoint`` that first records ``validate``: the parse's end (or the route's) to now."""

    def mark_validated() -> None:
        phases = _current.get()
        if phases is not None:
            since = phases.parsed_at if phases.parsed_at is not None else phases.routed_at
            phases.add("validate", time.perf_counter() - since)

    if is_coroutine:

        @wraps(endpoint)
        async def timed_async(**values: Any) -> Any:
            mark_validated()
            return await endpoint(**values)

        return timed_async

    @wraps(endpoint)
    def timed_sync(**values: Any) -> Any:
        mark_validated()
        return endpoint(**values)

    return timed_sync


class TimedRoute(APIRoute):
    """An API route that times ``receive``, ``parse`` and ``validate`` of its requests.

    FastAPI reads and validates the body and then calls the endpoint; the
    endpoint is wrapped (:func:`functools.wraps`: FastAPI reads the signature
    and the annotations' module through ``__wrapped__``) so that its first
    moment closes ``validate``.
    """

    def __init__(self, path: str, endpoint: Endpoint, **kwargs: Any) -> None:
        timed = _timed_endpoint(endpoint, inspect.iscoroutinefunction(endpoint))
        super().__init__(path, timed, **kwargs)

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        """FastAPI's handler, entered with the ``receive`` phase closed."""
        handler = super().get_route_handler()

        async def timed_handler(request: Request) -> Response:
            phases = _current.get()
            if phases is not None:
                phases.routed_at = time.perf_counter()
                phases.add("receive", phases.routed_at - phases.started_at)
            return await handler(_TimedRequest(request.scope, request.receive))

        return timed_handler
