"""Request guard in front of the routes: a request body must be JSON.

A body sent with a ``Content-Type`` that is not JSON (``text/plain``, a form,
XML) gets a 415 ``unsupported-media-type`` problem naming the type, instead of
a confusing validation error about bytes. A body without a ``Content-Type``
is left to the JSON parser. The body size cap is
:class:`service.body_limit.BodyLimitMiddleware`.
"""

from __future__ import annotations

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Receive, Scope, Send

from service.errors import unsupported_media_type

__all__ = ["JsonBodyGuard", "is_json"]


def is_json(content_type: str) -> bool:
    """``application/json`` or any ``+json`` media type, parameters ignored."""
    media_type = content_type.split(";", 1)[0].strip().lower()
    return media_type == "application/json" or (
        media_type.startswith("application/") and media_type.endswith("+json")
    )


def _has_body(headers: Headers) -> bool:
    length = headers.get("content-length")
    if length is not None:
        return length.strip() != "0"
    return "transfer-encoding" in headers


class JsonBodyGuard:
    """Pure ASGI middleware: refuse a request body that is declared as something else."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer 415 for a non-JSON body; pass everything else on."""
        if scope["type"] == "http":
            headers = Headers(scope=scope)
            content_type = headers.get("content-type")
            if content_type is not None and _has_body(headers) and not is_json(content_type):
                await unsupported_media_type(content_type)(scope, receive, send)
                return
        await self.app(scope, receive, send)
