"""Request guards in front of the routes: Host, media type, JSON shape, body pace; headers.

- :class:`HostGuard`: the ``Host`` header must be one of ``allowed_hosts``
  (``*.example.com`` patterns allowed); with none configured and the server on
  loopback, only loopback names (``localhost``, ``127.0.0.1``, ``[::1]``), which
  keeps a DNS-rebinding page from reaching an open local service. A 400
  ``invalid-host`` problem otherwise (``/livez`` and ``/readyz`` excepted: probes
  send the pod's address).
- :class:`JsonBodyGuard`: a body sent with a ``Content-Type`` that is not JSON
  gets a 415 ``unsupported-media-type`` problem; a JSON body nested deeper than
  ``max_json_depth`` or with a key twice in one object gets a 422 ``validation``
  problem (JSON's last-one-wins would silently drop a value); a body whose next
  piece does not come within ``body_timeout`` seconds gets a 408.
- :data:`SECURITY_HEADERS` (``X-Content-Type-Options: nosniff``,
  ``X-Frame-Options: DENY``, ``Referrer-Policy: no-referrer``,
  ``Content-Security-Policy: frame-ancestors 'none'``) go on every answer
  with its request id (:class:`service.request_id.RequestIdMiddleware`).

The body size cap is :class:`service.body_limit.BodyLimitMiddleware`.
"""

from __future__ import annotations

import asyncio
import fnmatch
import json
from collections.abc import Awaitable
from typing import Any

import numpy as np
from starlette.datastructures import Headers
from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import body_too_large, problem, unsupported_media_type
from service.logs import get_logger

__all__ = ["SECURITY_HEADERS", "HostGuard", "JsonBodyGuard", "is_json", "json_shape_error"]

_log = get_logger("waypath.guards")
LOOPBACK_NAMES = ("localhost", "127.0.0.1", "[::1]", "::1")
#: Health probes come with the pod's address as Host (Kubernetes): never refused for it.
PROBE_PATHS = frozenset({"/livez", "/readyz"})
SECURITY_HEADERS = {
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "no-referrer",
    "Content-Security-Policy": "frame-ancestors 'none'",
}
_OPEN = np.zeros(256, dtype=np.int8)
_OPEN[[ord("["), ord("{")]] = 1
_OPEN[[ord("]"), ord("}")]] = -1
_MARK = _OPEN != 0
_MARK[[ord('"'), ord("\\")]] = True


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


class _DuplicateKey(ValueError):
    pass


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key)
        out[key] = value
    return out


def _depth(body: bytes) -> int:
    """The deepest nesting of ``[``/``{`` outside strings (vectorized over the brackets)."""
    data = np.frombuffer(body, dtype=np.uint8)
    marks = np.flatnonzero(_MARK[data])  # brackets, quotes and backslashes only
    if marks.size == 0:
        return 0
    kinds = data[marks]
    quotes = kinds == ord('"')
    if quotes.any():
        is_bs = kinds == ord("\\")
        if is_bs.any():  # a quote after an odd run of adjacent backslashes is escaped
            index = np.arange(marks.size)
            follows = np.zeros(marks.size, dtype=bool)  # right after the previous mark
            follows[1:] = marks[1:] == marks[:-1] + 1
            continues = np.zeros(marks.size, dtype=bool)  # a backslash run goes on here
            continues[1:] = is_bs[1:] & is_bs[:-1] & follows[1:]
            first = np.maximum.accumulate(np.where(continues, 0, index))
            odd_run = is_bs & ((index - first) % 2 == 0)
            escaped = np.zeros(marks.size, dtype=bool)
            escaped[1:] = odd_run[:-1] & follows[1:]
            quotes &= ~escaped
        inside = (np.cumsum(quotes) % 2 == 1) & ~quotes
        steps = np.where(inside, 0, _OPEN[kinds])
    else:
        steps = _OPEN[kinds]
    return int(np.cumsum(steps, dtype=np.int64).max(initial=0))


def json_shape_error(body: bytes, max_depth: int) -> str | None:
    """Why a JSON body is refused (too deep, a duplicate key), or None. Invalid JSON passes."""
    # nesting needs an opening bracket a level: with few brackets in all, no need to look
    brackets = body.count(b"[") + body.count(b"{")
    depth = _depth(body) if brackets > max_depth else 0
    if depth > max_depth:
        return (
            f"the JSON body is nested {depth} deep, over the limit of {max_depth} (max_json_depth)"
        )
    try:
        json.loads(body, object_pairs_hook=_no_duplicates)
    except _DuplicateKey as dup:
        return f"the JSON body has the key {str(dup)!r} twice in one object"
    except (ValueError, RecursionError):
        return None  # not JSON: the route's parser names the error
    return None


class JsonBodyGuard:
    """Pure ASGI middleware: media type, JSON depth and duplicate keys, body read timeout."""

    def __init__(
        self,
        app: ASGIApp,
        max_depth: int = 32,
        body_timeout: float = 30.0,
        max_body_bytes: int = 4 * 1024 * 1024,
    ) -> None:
        self.app = app
        self.max_body_bytes = max_body_bytes
        self.max_depth = max_depth
        self.body_timeout = body_timeout

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Answer 415/422/408 for a body that cannot be right; pass everything else on."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = Headers(scope=scope)
        content_type = headers.get("content-type")
        if not _has_body(headers):
            await self.app(scope, receive, send)
            return
        if content_type is not None and not is_json(content_type):
            await unsupported_media_type(content_type)(scope, receive, send)
            return
        chunks: list[bytes] = []
        while True:
            try:
                message = await asyncio.wait_for(receive(), timeout=self.body_timeout)
            except HTTPException as exc:  # the size cap, counted by BodyLimitMiddleware
                await body_too_large(self.max_body_bytes)(scope, receive, send)
                del exc
                return
            except TimeoutError:
                detail = (
                    f"the request body did not arrive within {self.body_timeout:g} s (body_timeout)"
                )
                await problem("request-timeout", 408, "Request timeout", detail)(
                    scope, receive, send
                )
                return
            if message["type"] != "http.request":  # the client went away
                return
            chunks.append(message.get("body", b""))
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        if len(body) > 65536:  # a large body is checked off the event loop
            error = await asyncio.to_thread(json_shape_error, body, self.max_depth)
        else:
            error = json_shape_error(body, self.max_depth)
        if error is not None:
            await problem(
                "validation", 422, "The request is not valid", error, [(["body"], error)]
            )(scope, receive, send)
            return
        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if not replayed:
                replayed = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        if scope.get("method") != "POST":
            await self.app(scope, replay, send)
            return
        await _cancel_when_gone(self.app(scope, replay, send), receive)


#: Seconds a request runs before its client is watched for a disconnect (most end sooner).
WATCH_AFTER = 0.05


async def _cancel_when_gone(serve: Awaitable[None], receive: Receive) -> None:
    """Serve, and cancel the work (a planner call is killed) when the client disconnects.

    The watcher starts once the work has run :data:`WATCH_AFTER` seconds: a
    disconnect before then is still seen (the server queues it for
    ``receive``), and the many requests that end sooner never pay for it.
    """
    work = asyncio.ensure_future(serve)
    try:
        done, _ = await asyncio.wait({work}, timeout=WATCH_AFTER)
    except asyncio.CancelledError:  # the server stops: so does the work
        work.cancel()
        raise
    if done:
        await work
        return

    async def disconnected() -> None:
        while (await receive())["type"] != "http.disconnect":
            pass

    watcher = asyncio.ensure_future(disconnected())
    try:
        await asyncio.wait({work, watcher}, return_when=asyncio.FIRST_COMPLETED)
    finally:
        if not work.done():
            work.cancel()
            _log.info("client-gone", cancelled=True)
        watcher.cancel()
    try:
        await work
    except asyncio.CancelledError:
        if not watcher.cancelled() and watcher.done():
            return  # the client went away: nobody to answer
        raise


def _host_of(scope: Scope) -> str:
    host = Headers(scope=scope).get("host", "")
    if host.startswith("["):
        return host.split("]", 1)[0] + "]"
    return host.rsplit(":", 1)[0] if host.count(":") == 1 else host


class HostGuard:
    """Pure ASGI middleware: refuse a ``Host`` header outside the allow-list (400)."""

    def __init__(self, app: ASGIApp, allowed: list[str]) -> None:
        self.app = app
        self.allowed = [pattern.lower() for pattern in allowed]

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass a request whose ``Host`` matches; answer 400 ``invalid-host`` otherwise."""
        if scope["type"] == "http" and scope.get("path") not in PROBE_PATHS:
            host = _host_of(scope).lower()
            if not any(fnmatch.fnmatchcase(host, pattern) for pattern in self.allowed):
                detail = f"Host {host!r} is not one this service answers to (allowed_hosts)"
                answer = problem(
                    "invalid-host",
                    400,
                    "Invalid Host header",
                    detail,
                    [(["header", "host"], detail)],
                )
                await answer(scope, receive, send)
                return
        await self.app(scope, receive, send)
