"""API keys with scopes, and the rule that an open service listens on loopback only.

Keys come from ``WAYPATH_API_KEYS`` (or the file ``WAYPATH_API_KEYS_FILE``): a
JSON list ``[{"name", "sha256": "<hex of the key>", "scopes": [...]}]``. Only
the SHA-256 of a key is configured; a request's key (``Authorization: Bearer
<key>`` or ``X-API-Key: <key>``) is hashed and compared with every configured
hash by :func:`hmac.compare_digest`. Keys are never logged; the key's
``name`` is the request's owner (stored with what it stores, in its log line).

Scopes: ``plan`` (the planning endpoints), ``store`` (stored trajectories,
programs, and ``?store=true``), ``admin`` (``/metrics``, the test faults,
deleting what another key stored). ``/livez``, ``/readyz`` and the API
documents need no key. A missing or unknown key is a 401 ``unauthorized``
problem, a key without the scope a 403 ``forbidden`` one.

With no keys configured the service is open, and :func:`check_start_up`
allows that only on a loopback address unless ``WAYPATH_AUTH=none`` says so.
"""

from __future__ import annotations

import hashlib
import hmac
import ipaddress
import json
import re
import sys
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from starlette.types import ASGIApp, Receive, Scope, Send

from service.errors import problem
from service.settings import Settings

__all__ = [
    "ApiKey",
    "AuthMiddleware",
    "KeyScope",
    "bind_host",
    "check_start_up",
    "current_owner",
    "current_scopes",
    "is_loopback",
    "load_keys",
    "required_scopes",
]

KeyScope = Literal["plan", "store", "admin"]
SCOPES: frozenset[str] = frozenset({"plan", "store", "admin"})
PUBLIC_PATHS = frozenset({"/livez", "/readyz", "/openapi.json", "/docs", "/redoc"})
_PLANNING_POSTS = frozenset(
    {"/v1/trajectories", "/v1/trajectories/cartesian", "/v1/trajectories/track"}
)
_HEX64 = re.compile(r"[0-9a-f]{64}")

_owner: ContextVar[str | None] = ContextVar("waypath_owner", default=None)
_scopes: ContextVar[frozenset[str] | None] = ContextVar("waypath_scopes", default=None)


@dataclass(frozen=True)
class ApiKey:
    """One configured key: its name, the SHA-256 of the key (hex) and its scopes."""

    name: str
    sha256: str
    scopes: frozenset[str]


def current_owner() -> str | None:
    """The name of the API key of the request being served (None: open service)."""
    return _owner.get()


def current_scopes() -> frozenset[str]:
    """The scopes of the request's key (every scope on an open service)."""
    scopes = _scopes.get()
    return SCOPES if scopes is None else scopes


def load_keys(settings: Settings) -> list[ApiKey]:
    """Parse the configured keys; a malformed entry stops the start with a clear message."""
    text = settings.api_keys
    if settings.api_keys_file:
        text = Path(settings.api_keys_file).read_text()
    if not text or not text.strip():
        return []
    entries = json.loads(text)
    if not isinstance(entries, list):
        raise ValueError("WAYPATH_API_KEYS must be a JSON list of {name, sha256, scopes}")
    keys = []
    for index, entry in enumerate(entries):
        where = f"WAYPATH_API_KEYS[{index}]"
        if not isinstance(entry, dict) or set(entry) - {"name", "sha256", "scopes"}:
            raise ValueError(f"{where} must be an object with name, sha256 and scopes")
        name, digest, scopes = entry.get("name"), entry.get("sha256"), entry.get("scopes")
        if not isinstance(name, str) or not name:
            raise ValueError(f"{where}.name must be a non-empty string")
        if not isinstance(digest, str) or not _HEX64.fullmatch(digest.lower()):
            raise ValueError(f"{where}.sha256 must be 64 hex digits (the SHA-256 of the key)")
        if not isinstance(scopes, list) or not set(scopes) <= SCOPES or not scopes:
            raise ValueError(f"{where}.scopes must be a non-empty list of {sorted(SCOPES)}")
        keys.append(ApiKey(name, digest.lower(), frozenset(scopes)))
    return keys


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address or ``localhost``."""
    if host.strip("[]") == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def bind_host(settings: Settings, argv: list[str] | None = None) -> str | None:
    """The address the server listens on: the setting, uvicorn's ``--host``, or None (unknown)."""
    if settings.bind_host:
        return settings.bind_host
    args = sys.argv if argv is None else argv
    if not any(arg.endswith("uvicorn") or "uvicorn" in arg for arg in args[:2]):
        return None
    for k, arg in enumerate(args):
        if arg == "--host" and k + 1 < len(args):
            return args[k + 1]
        if arg.startswith("--host="):
            return arg.split("=", 1)[1]
    return "127.0.0.1"  # uvicorn's default


def check_start_up(settings: Settings, keys: list[ApiKey]) -> None:
    """Refuse to serve openly beyond loopback unless ``WAYPATH_AUTH=none`` says so."""
    host = bind_host(settings)
    if keys or settings.auth == "none" or host is None or is_loopback(host):
        return
    raise RuntimeError(
        f"waypath is bound to {host} with no API keys: set WAYPATH_API_KEYS (or "
        "WAYPATH_API_KEYS_FILE), or WAYPATH_AUTH=none to serve without keys on purpose"
    )


def required_scopes(method: str, path: str, query: str) -> frozenset[str]:
    """The scopes a request needs (empty: public)."""
    if path in PUBLIC_PATHS or path.startswith("/docs/"):
        return frozenset()
    if path == "/metrics" or path.startswith("/v1/_faults"):
        return frozenset({"admin"})
    stores = re.search(r"(^|&)store=(true|1|yes|on)(&|$)", query.lower()) is not None
    if path.startswith("/v1/programs"):
        return frozenset({"store"})
    if path.startswith("/v1/trajectories/") and not (method == "POST" and path in _PLANNING_POSTS):
        return frozenset({"store"})
    return frozenset({"plan", "store"}) if stores else frozenset({"plan"})


def _presented_key(scope: Scope) -> str | None:
    for name, value in scope.get("headers", []):
        if name == b"authorization":
            kind, _, token = value.decode("latin-1").partition(" ")
            if kind.lower() == "bearer" and token.strip():
                return token.strip()
        elif name == b"x-api-key" and value.strip():
            return value.decode("latin-1").strip()
    return None


def _match(keys: list[ApiKey], presented: str) -> ApiKey | None:
    digest = hashlib.sha256(presented.encode("utf-8")).hexdigest()
    found = None
    for key in keys:  # compare with every key, so the time does not tell which one matched
        if hmac.compare_digest(digest, key.sha256):
            found = key
    return found


class AuthMiddleware:
    """Pure ASGI middleware: the key's scopes against the path's; 401 or 403 problems."""

    def __init__(self, app: ASGIApp, keys: list[ApiKey], open_beyond_loopback: bool) -> None:
        self.app = app
        self.keys = keys
        self.open_beyond_loopback = open_beyond_loopback

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve, refuse (401/403), or serve openly on loopback when no keys are set."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        needed = required_scopes(
            scope.get("method", "GET"),
            scope.get("path", ""),
            scope.get("query_string", b"").decode("latin-1"),
        )
        if not self.keys:
            server = scope.get("server") or ("127.0.0.1", 0)
            if needed and not self.open_beyond_loopback and not is_loopback(str(server[0])):
                await self._refuse(scope, receive, send, 401, "no API keys are configured")
                return
            await self.app(scope, receive, send)
            return
        presented = _presented_key(scope)
        key = None if presented is None else _match(self.keys, presented)
        if needed and key is None:
            why = "no API key sent" if presented is None else "the API key is not known"
            await self._refuse(scope, receive, send, 401, why)
            return
        missing = needed - (key.scopes if key else frozenset())
        if missing:
            assert key is not None
            await self._refuse(
                scope, receive, send, 403, f"the key {key.name!r} lacks the scope {sorted(missing)}"
            )
            return
        owner = _owner.set(key.name if key else None)
        scopes = _scopes.set(key.scopes if key else frozenset())
        try:
            await self.app(scope, receive, send)
        finally:
            _owner.reset(owner)
            _scopes.reset(scopes)

    async def _refuse(
        self, scope: Scope, receive: Receive, send: Send, status: int, why: str
    ) -> None:
        if status == 401:
            detail = f"{why}: send Authorization: Bearer <key> or X-API-Key: <key>"
            answer = problem(
                "unauthorized", 401, "Unauthorized", detail, [(["header", "authorization"], detail)]
            )
            answer.headers["WWW-Authenticate"] = 'Bearer realm="waypath"'
        else:
            answer = problem(
                "forbidden", 403, "Forbidden", why, [(["header", "authorization"], why)]
            )
        await answer(scope, receive, send)
