"""Structured logs: one JSON object a line on stderr, every line with its request id.

:func:`configure_logging` routes the standard library's loggers (waypath's
own, uvicorn's, asyncio's) through structlog's JSON renderer, so a traceback
is one ``exception`` field of one line, never loose text. The request log is
one ``request`` event per answer (method, route, status, duration, planner
status and time), written by the metrics middleware through
:func:`request_log`; uvicorn's own
access log is switched off. Repeats of one asyncio message (a client that went
away while a stream was written: "socket.send() raised exception.") are
written once a minute with a count, not thousands of times.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

import structlog
from starlette.types import Scope

from service.request_id import current_request_id
from service.timing import current_phases

__all__ = ["configure_logging", "get_logger", "note_planner", "request_log"]

_planner_note: ContextVar[dict[str, Any] | None] = ContextVar("waypath_planner", default=None)


def _add_request_id(_logger: Any, _method: str, event: dict[str, Any]) -> dict[str, Any]:
    request_id = current_request_id()
    if request_id is not None:
        event.setdefault("request_id", request_id)
    return event


class _OncePerMinute(logging.Filter):
    """Let one message of a logger through once a minute, with the count of those held back."""

    def __init__(self) -> None:
        super().__init__()
        self._seen: dict[str, tuple[float, int]] = {}

    def filter(self, record: logging.LogRecord) -> bool:
        key = str(record.msg)
        now = time.monotonic()
        last, held = self._seen.get(key, (-1e9, 0))
        if now - last < 60.0:
            self._seen[key] = (last, held + 1)
            return False
        self._seen[key] = (now, 0)
        if held:
            record.msg = f"{record.msg} (and {held} more in the last minute)"
        return True


_SHARED: list[Any] = [
    structlog.contextvars.merge_contextvars,
    structlog.stdlib.add_log_level,
    structlog.stdlib.add_logger_name,
    structlog.processors.TimeStamper(fmt="iso", utc=True),
    _add_request_id,
]


def configure_logging(level: str = "INFO") -> None:
    """JSON lines on stderr for structlog and the standard library (idempotent)."""
    structlog.configure(
        processors=[
            *_SHARED,
            structlog.stdlib.ProcessorFormatter.wrap_for_formatter,
        ],
        logger_factory=structlog.stdlib.LoggerFactory(),
        wrapper_class=structlog.stdlib.BoundLogger,
        cache_logger_on_first_use=True,
    )
    formatter = structlog.stdlib.ProcessorFormatter(
        foreign_pre_chain=_SHARED,
        processors=[
            structlog.stdlib.ProcessorFormatter.remove_processors_meta,
            structlog.processors.dict_tracebacks,
            structlog.processors.JSONRenderer(),
        ],
    )
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(formatter)
    handler.set_name("waypath-json")
    root = logging.getLogger()
    root.handlers = [h for h in root.handlers if h.get_name() != "waypath-json"] + [handler]
    root.setLevel(level.upper())
    for name in ("uvicorn", "uvicorn.error"):
        logger = logging.getLogger(name)
        logger.handlers = []
        logger.propagate = True
    access = logging.getLogger("uvicorn.access")
    access.handlers = []
    access.propagate = False
    asyncio_logger = logging.getLogger("asyncio")
    if not any(isinstance(f, _OncePerMinute) for f in asyncio_logger.filters):
        asyncio_logger.addFilter(_OncePerMinute())


def get_logger(name: str) -> Any:
    """A structlog logger (events as keyword arguments)."""
    return structlog.get_logger(name)


def note_planner(**fields: Any) -> None:
    """Add planner fields (status, seconds) to the current request's log line."""
    note = _planner_note.get()
    if note is not None:
        note.update(fields)


@contextmanager
def request_log(scope: Scope) -> Iterator[Callable[[int], None]]:
    """Collect planner notes during a request; the yielded function logs the ``request`` event."""
    note: dict[str, Any] = {}
    token = _planner_note.set(note)
    start = time.perf_counter()

    def write(status: int) -> None:
        route = getattr(scope.get("route"), "path", None)
        _access.info(
            "request",
            method=scope.get("method"),
            path=scope.get("path"),
            route=route if isinstance(route, str) else "unmatched",
            status=status,
            duration_ms=round((time.perf_counter() - start) * 1e3, 3),
            **{f"planner_{k}": v for k, v in note.items()},
            **_phases_field(),
        )

    try:
        yield write
    finally:
        _planner_note.reset(token)


def _phases_field() -> dict[str, Any]:
    phases = current_phases()
    return {"phases_ms": phases} if phases else {}


_access = get_logger("waypath.access")
