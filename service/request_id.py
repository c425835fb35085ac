"""Request ids: ``X-Request-ID`` accepted (or made), echoed on every answer, in every log line.

The id lives in a context variable for the duration of the request, so the
problem documents (:func:`service.errors.problem`) and the structured logs
find it without being handed it. A client's id is kept when it is short and
printable (at most 128 characters of ``[A-Za-z0-9._:-]``); otherwise, or
when there is none, a new random one is made.
"""

from __future__ import annotations

import random
import re
from contextvars import ContextVar

from starlette.datastructures import MutableHeaders
from starlette.types import ASGIApp, Message, Receive, Scope, Send

__all__ = ["REQUEST_ID_HEADER", "RequestIdMiddleware", "current_request_id"]

REQUEST_ID_HEADER = "X-Request-ID"
_VALID = re.compile(r"[A-Za-z0-9._:-]{1,128}")
_request_id: ContextVar[str | None] = ContextVar("waypath_request_id", default=None)


def current_request_id() -> str | None:
    """The id of the request being served (None outside a request)."""
    return _request_id.get()


def _accepted(value: str | None) -> str:
    if value is not None and _VALID.fullmatch(value):
        return value
    # a correlation id, not a secret: 128 random bits without a getrandom() call per request
    # (random reseeds itself in every forked worker)
    return f"{random.getrandbits(128):032x}"


class RequestIdMiddleware:
    """Pure ASGI middleware: set the request id; add it (and ``headers``) to every answer."""

    def __init__(self, app: ASGIApp, headers: dict[str, str] | None = None) -> None:
        self.app = app
        self.headers = dict(headers or {})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request with its id set."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        sent = None
        for name, value in scope.get("headers", []):
            if name == b"x-request-id":
                sent = value.decode("latin-1")
                break
        request_id = _accepted(sent)
        token = _request_id.set(request_id)
        scope.setdefault("state", {})["request_id"] = request_id

        async def send_with_id(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = MutableHeaders(scope=message)
                headers[REQUEST_ID_HEADER] = request_id
                for name, value in self.headers.items():
                    headers.setdefault(name, value)
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        finally:
            _request_id.reset(token)
