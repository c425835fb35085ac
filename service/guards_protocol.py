"""uvicorn's HTTP/1.1 protocol with a header read timeout.

uvicorn's h11 protocol waits for a request's headers as long as the client
keeps the connection open: a thousand clients that send half a request line
hold a thousand connections (and count against ``--limit-concurrency``)
forever. :class:`HeaderTimeoutProtocol` closes a connection whose next
request's headers are not complete ``header_timeout`` seconds
(``WAYPATH_HEADER_TIMEOUT``, default 10) after the connection opened or the
previous answer ended. Bodies have their own timeout (``body_timeout``,
:class:`service.guards.JsonBodyGuard`); idle keep-alive connections close
after uvicorn's ``--timeout-keep-alive``.

Select it with ``--http service.guards_protocol:HeaderTimeoutProtocol`` (or
``UVICORN_HTTP``, as ``make serve`` and the image do).
"""

from __future__ import annotations

import asyncio
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

from service.settings import get_settings

__all__ = ["HeaderTimeoutProtocol"]


class HeaderTimeoutProtocol(H11Protocol):
    """:class:`~uvicorn.protocols.http.h11_impl.H11Protocol` that drops slow request heads."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.header_timeout = get_settings().header_timeout
        self._header_timer: asyncio.TimerHandle | None = None
        self._cycle_at_arm: object = None

    def _arm(self) -> None:
        self._disarm()
        if self.header_timeout > 0:
            self._cycle_at_arm = self.cycle
            self._header_timer = self.loop.call_later(self.header_timeout, self._headers_late)

    def _disarm(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None

    def _waiting_for_head(self) -> bool:
        return self.cycle is None or self.cycle.response_complete

    def _headers_late(self) -> None:
        self._header_timer = None
        waiting = self._waiting_for_head() and self.cycle is self._cycle_at_arm
        if waiting and not self.transport.is_closing():
            self.transport.close()  # no complete request head in time: drop the connection

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """Accept the connection and start waiting for its first request head."""
        super().connection_made(transport)
        self._arm()

    def connection_lost(self, exc: Exception | None) -> None:
        """Forget the timer with the connection."""
        self._disarm()
        super().connection_lost(exc)

    def handle_events(self) -> None:
        """Parse as uvicorn does; a complete request head stops the timer."""
        super().handle_events()
        if self._header_timer is not None and self.cycle is not self._cycle_at_arm:
            self._disarm()

    def on_response_complete(self) -> None:
        """After an answer, the next request's head is waited for as long again."""
        super().on_response_complete()
        if not self.transport.is_closing() and self._waiting_for_head():
            self._arm()
