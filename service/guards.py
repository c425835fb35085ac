"""Request guards in front of the routes: body size and body media type.

FastAPI 0.167's ``max_body_size`` answers a request whose ``Content-Length``
is over the limit with a plain-text ``Content Too Large`` that bypasses the
problem handlers (its middleware replaces whatever response the app starts).
This guard enforces the same limit itself, so every 413 is the
``application/problem+json`` of :func:`service.errors.body_too_large`:

- a declared ``Content-Length`` over the limit is refused before the body is read;
- a body without a length (chunked) is counted as it arrives, and the first
  byte over the limit raises a 413 ``HTTPException`` in the route reading it,
  which the problem handler answers.

A body sent with a ``Content-Type`` that is not JSON gets a 415 problem.
"""

from __future__ import annotations

from starlette.datastructures import Headers
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import body_too_large, unsupported_media_type

__all__ = ["RequestGuards", "is_json"]


def is_json(content_type: str) -> bool:
    """``application/json`` or any ``+json`` media type, parameters ignored."""
    media_type = content_type.split(";", 1)[0].strip().lower()
    return media_type == "application/json" or (
        media_type.startswith("application/") and media_type.endswith("+json")
    )


def _content_length(headers: Headers) -> int | None:
    value = headers.get("content-length")
    return int(value) if value is not None and value.isdigit() else None


class RequestGuards:
    """Pure ASGI middleware: body size limit and JSON-only bodies."""

    def __init__(self, app: ASGIApp, max_body_bytes: int) -> None:
        self.app = app
        self.max_body_bytes = max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Refuse an oversize or non-JSON body; count the bytes of the others."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = Headers(scope=scope)
        length = _content_length(headers)
        if length is not None and length > self.max_body_bytes:
            await body_too_large(self.max_body_bytes)(scope, receive, send)
            return
        content_type = headers.get("content-type")
        has_body = length != 0 and (length is not None or "transfer-encoding" in headers)
        if content_type is not None and has_body and not is_json(content_type):
            await unsupported_media_type(content_type)(scope, receive, send)
            return
        received = 0

        async def receive_counted() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > self.max_body_bytes:
                    raise HTTPException(status_code=413)
            return message

        await self.app(scope, receive_counted, send)
