"""The last net: an exception no handler took becomes one 500 problem and one log line.

Starlette's outermost error middleware answers an unhandled exception and then
raises it again, so the server logs a second traceback. This middleware sits
inside the others and catches it first: the client gets a 500 ``internal``
problem naming the request id (when no answer has started), and the log gets
one ``unhandled-exception`` event with the traceback as a field.
"""

from __future__ import annotations

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import problem
from service.logs import get_logger
from service.request_id import current_request_id

__all__ = ["FailsafeMiddleware"]


class FailsafeMiddleware:
    """Pure ASGI middleware: answer and log an unhandled exception exactly once."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app
        self.log = get_logger("waypath.errors")

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve the request; on an unhandled exception answer 500 if nothing was sent yet."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def send_and_note(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, send_and_note)
        except Exception:
            self.log.exception(
                "unhandled-exception", method=scope.get("method"), path=scope.get("path")
            )
            if not started:
                detail = f"An unexpected error occurred (request id {current_request_id()})"
                await problem("internal", 500, "Internal error", detail)(scope, receive, send)
