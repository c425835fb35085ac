"""Every named OpenAPI example of every endpoint works when tried (as from /docs)."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

pytestmark = pytest.mark.http


def _examples(spec: dict[str, Any]) -> list[tuple[str, str, str, Any]]:
    out = []
    for path, ops in spec["paths"].items():
        for verb, op in ops.items():
            content = op.get("requestBody", {}).get("content", {}).get("application/json", {})
            for name, example in content.get("examples", {}).items():
                out.append((verb, path, name, example["value"]))
    return out


def test_every_example_succeeds_with_a_true_certificate(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    examples = _examples(spec)
    assert len(examples) >= 6
    failures = []
    for verb, path, name, value in examples:
        if "{" in path:
            continue  # examples of nested resources are exercised by their own tests
        r = http.request(verb.upper(), path, json=value)
        if not r.is_success:  # 200, or 201 for a created resource
            failures.append((path, name, r.status_code, r.text[:300]))
            continue
        if not r.headers["content-type"].startswith("application/json"):
            continue  # a picture (POST /v1/plots)
        body = r.json()
        if "verification" in body and body["verification"]["ok"] is not True:
            failures.append((path, name, "certificate not ok"))
    assert not failures, failures


def test_every_post_endpoint_has_named_examples(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    for path, ops in spec["paths"].items():
        op = ops.get("post")
        if op is None or "requestBody" not in op or "{" in path:
            continue
        content = op["requestBody"]["content"]["application/json"]
        assert content.get("examples"), f"POST {path} has no named examples"


def test_docs_page_is_served(http: httpx.Client) -> None:
    r = http.get("/docs")
    assert r.status_code == 200 and "swagger" in r.text.lower()
