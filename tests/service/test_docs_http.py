"""/docs, /redoc and /openapi.json: local assets only, problems as problem+json, real examples."""

from __future__ import annotations

import json
import re
from typing import Any

import httpx
import numpy as np
import pytest

from service.openapi import RESPONSE_EXAMPLES
from service.openapi_examples import request_examples

pytestmark = pytest.mark.http

_URL = re.compile(r"""(?:src|href)\s*=\s*["']([^"']+)["']""")
_CDN_HOSTS = (
    "cdn.jsdelivr",
    "unpkg.com",
    "fonts.googleapis",
    "fonts.gstatic",
    "cdnjs",
    "cdn.redoc",
)


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_doc_pages_load_only_local_assets(http: httpx.Client, page: str) -> None:
    r = http.get(page)
    assert r.status_code == 200
    assert "http://" not in r.text and "https://" not in r.text, "a served page names a host"
    refs = _URL.findall(r.text)
    assert any(ref.endswith(".js") for ref in refs)
    for ref in refs:
        assert ref.startswith("/static/"), ref
        asset = http.get(ref)
        assert asset.status_code == 200, ref
        assert len(asset.content) > 100
        if ref.endswith((".js", ".css")):
            for host in _CDN_HOSTS:
                assert host not in asset.text, (ref, host)


def test_vendored_assets_carry_their_licences(http: httpx.Client) -> None:
    for ref in ("/static/swagger-ui/LICENSE", "/static/redoc/LICENSE"):
        assert http.get(ref).status_code == 200


def _operations(spec: dict[str, Any]) -> list[tuple[str, str, dict[str, Any]]]:
    return [(p, v, op) for p, ops in spec["paths"].items() for v, op in ops.items()]


def test_every_error_response_is_declared_as_a_problem(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    assert "Problem" in spec["components"]["schemas"]
    for path, verb, op in _operations(spec):
        responses = op["responses"]
        assert "default" in responses, (verb, path)
        for status, response in responses.items():
            if status != "default" and int(status) < 400:
                continue
            content = response["content"]
            assert list(content) == ["application/problem+json"], (verb, path, status)
            assert content["application/problem+json"]["schema"] == {
                "$ref": "#/components/schemas/Problem"
            }


def test_the_server_sends_what_the_document_declares(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json={"method": "cubic"})
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert {"type", "title", "status", "detail", "errors"} <= set(r.json())


def test_stream_events_have_schemas(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    op = spec["paths"]["/v1/trajectories/{trajectory_id}/stream"]["get"]
    media = op["responses"]["200"]["content"]["text/event-stream"]
    schemas = spec["components"]["schemas"]
    for ref in media["x-events"].values():
        assert ref["$ref"].split("/")[-1] in schemas
    event = set(schemas["SetpointEvent"]["properties"])
    assert event == {"t", "position", "velocity", "acceleration"}


def _close(a: Any, b: Any) -> bool:
    return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), atol=1e-6))


def test_answer_examples_are_real_answers(http: httpx.Client) -> None:
    """Each stored 200 example is what the server answers now to its request example.

    After a change of a method's answers, regenerate them:
    ``python -m service.openapi_examples http://127.0.0.1:8000``.
    """
    stored = json.loads(RESPONSE_EXAMPLES.read_text())
    spec = http.get("/openapi.json").json()
    requests = {(path, name): body for path, name, body in request_examples(spec)}
    assert sum(len(v) for v in stored.values()) >= 6
    for path, answers in stored.items():
        op = spec["paths"][path]["post"]
        success = op["responses"].get("200") or op["responses"]["201"]
        assert set(success["content"]["application/json"]["examples"]) == set(answers)
        for name, answer in answers.items():
            fresh = http.post(path, json=requests[(path, name)]).json()
            assert set(fresh) == set(answer), (path, name)
            for key in ("breakpoints", "coefficients", "path", "length", "duration"):
                if key in answer:
                    assert _close(fresh[key], answer[key]), (path, name, key)
            if "verification" in answer:
                assert answer["verification"]["ok"] is True
