"""Write ``schemas/examples/responses.json``: real answers to the named request examples.

Run against a live server (``python -m service.openapi_examples http://127.0.0.1:8000``):
every named example of every POST endpoint without a path parameter is sent, and
the first :data:`MAX_PER_ENDPOINT` successful answers of at most
:data:`MAX_EXAMPLE_BYTES` (JSON) are kept under their path and example name.
:mod:`service.openapi` attaches them as the 200 examples;
``tests/service/test_docs_http.py`` checks that they are still the answers.
"""

from __future__ import annotations

import json
import sys
from typing import Any

import httpx

from service.openapi import RESPONSE_EXAMPLES

__all__ = ["MAX_EXAMPLE_BYTES", "MAX_PER_ENDPOINT", "collect", "request_examples"]

#: Largest answer kept as an example (bytes of compact JSON).
MAX_EXAMPLE_BYTES = 30_000
#: Most answers kept per endpoint (the first ones, in the order of the request examples).
MAX_PER_ENDPOINT = 3


def request_examples(spec: dict[str, Any]) -> list[tuple[str, str, Any]]:
    """``(path, example name, request body)`` of every POST example without a path parameter."""
    out = []
    for path, ops in spec["paths"].items():
        op = ops.get("post")
        if op is None or "{" in path:
            continue
        content = op.get("requestBody", {}).get("content", {}).get("application/json", {})
        for name, example in content.get("examples", {}).items():
            out.append((path, name, example["value"]))
    return out


def collect(client: httpx.Client) -> dict[str, dict[str, Any]]:
    """The kept answers by path and example name."""
    spec = client.get("/openapi.json").json()
    answers: dict[str, dict[str, Any]] = {}
    for path, name, body in request_examples(spec):
        if len(answers.get(path, {})) >= MAX_PER_ENDPOINT:
            continue
        response = client.post(path, json=body)
        if response.status_code not in (200, 201) or "json" not in response.headers["content-type"]:
            continue
        if len(json.dumps(response.json(), separators=(",", ":"))) <= MAX_EXAMPLE_BYTES:
            answers.setdefault(path, {})[name] = response.json()
    return answers


def main(base_url: str) -> None:
    """Collect the answers from ``base_url`` and write them next to the request examples."""
    with httpx.Client(base_url=base_url, timeout=120.0) as client:
        answers = collect(client)
    RESPONSE_EXAMPLES.write_text(json.dumps(answers, indent=1, sort_keys=True) + "\n")
    count = sum(len(v) for v in answers.values())
    print(f"wrote {count} answers for {len(answers)} endpoints to {RESPONSE_EXAMPLES}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "http://127.0.0.1:8000")
