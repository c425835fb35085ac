"""API keys and scopes (filled in below); the caller's identity for the rest of the service."""

from __future__ import annotations

from contextvars import ContextVar

__all__ = ["current_owner"]

_owner: ContextVar[str | None] = ContextVar("waypath_owner", default=None)


def current_owner() -> str | None:
    """The name of the API key of the request being served (None: open service)."""
    return _owner.get()
