"""Check that an HTTP answer is the RFC 9457 problem document the contract describes."""

from __future__ import annotations

from typing import Any

import httpx

__all__ = ["assert_problem"]


def assert_problem(r: httpx.Response, status: int, slug: str) -> dict[str, Any]:
    """Assert ``r`` is a ``slug`` problem with ``status``; return its body."""
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body: dict[str, Any] = r.json()
    assert body["type"] == f"/problems/{slug}"
    assert body["status"] == status
    assert body["title"] and body["detail"]
    assert isinstance(body["errors"], list)
    return body
