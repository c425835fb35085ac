"""Post-processing of the generated OpenAPI document, in one place.

FastAPI declares every error response as ``application/json``; the service
answers ``application/problem+json`` (RFC 9457). :func:`install_openapi` rewrites
each operation's error responses to that media type with the ``Problem`` schema,
adds a ``default`` problem response and a 422 wherever input is read, documents
the SSE stream's events with their schemas, and attaches the stored real
answers (``schemas/examples/responses.json``) as 200 examples. Routes keep
declaring only what is particular to them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from pydantic import BaseModel

from schemas import Problem, examples
from schemas.setpoints import JointTrajectory, SetpointEvent, StreamEnd
from service.errors import PROBLEM_MEDIA_TYPE

__all__ = ["RESPONSE_EXAMPLES", "install_openapi", "postprocess"]

_PROBLEM_REF = {"$ref": "#/components/schemas/Problem"}
_VERBS = ("get", "put", "post", "delete", "patch")
RESPONSE_EXAMPLES = Path(examples.__file__).resolve().parent / "responses.json"
_SSE_EXAMPLE = (
    'id: 0\ndata: {"t": 0.0, "position": [0.0], "velocity": [0.0], "acceleration": [0.0]}\n\n'
    'event: end\ndata: {"setpoints": 1}\n\n'
)


def _add_schemas(spec: dict[str, Any], *models: type[BaseModel]) -> None:
    schemas = spec.setdefault("components", {}).setdefault("schemas", {})
    for model in models:
        schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
        schemas.update(schema.pop("$defs", {}))
        schemas.setdefault(model.__name__, schema)


def _problem_content(response: dict[str, Any]) -> None:
    response["content"] = {PROBLEM_MEDIA_TYPE: {"schema": _PROBLEM_REF}}


def _errors(op: dict[str, Any]) -> None:
    responses = op.setdefault("responses", {})
    reads_input = bool(op.get("parameters")) or "requestBody" in op
    if reads_input and "422" not in responses:
        responses["422"] = {"description": "Invalid input"}
    responses.setdefault("default", {"description": "An error (RFC 9457 problem document)"})
    for status, response in responses.items():
        if status == "default" or int(status) >= 400:
            _problem_content(response)


def _sse(op: dict[str, Any]) -> None:
    ok = op.get("responses", {}).get("200", {})
    media = ok.get("content", {}).get("text/event-stream")
    if media is None:
        return
    media["schema"] = {
        "type": "string",
        "description": (
            "Server-Sent Events: per setpoint `id: k` and `data:` a `SetpointEvent`; "
            "last `event: end` with `data:` a `StreamEnd`; `: keep-alive` comments between."
        ),
    }
    media["x-events"] = {
        "message": {"$ref": "#/components/schemas/SetpointEvent"},
        "end": {"$ref": "#/components/schemas/StreamEnd"},
    }
    media["example"] = _SSE_EXAMPLE


def _table(path: str, op: dict[str, Any]) -> None:
    """``/table``: JSON is a ``SetpointTable`` or a ROS ``JointTrajectory``; CSV is text."""
    content = op.get("responses", {}).get("200", {}).get("content", {})
    if not path.endswith("/table") or "text/csv" not in content:
        return
    content["application/json"]["schema"] = {
        "oneOf": [
            {"$ref": "#/components/schemas/SetpointTable"},
            {"$ref": "#/components/schemas/JointTrajectory"},
        ]
    }
    content["text/csv"]["schema"] = {"type": "string", "description": "`format=csv`"}


def _stored_examples() -> dict[str, Any]:
    if not RESPONSE_EXAMPLES.exists():
        return {}
    loaded: dict[str, Any] = json.loads(RESPONSE_EXAMPLES.read_text())
    return loaded


def _answer_examples(path: str, op: dict[str, Any], stored: dict[str, Any]) -> None:
    answers = stored.get(path)
    responses = op.get("responses", {})
    success = responses.get("200") or responses.get("201") or {}
    media = success.get("content", {}).get("application/json")
    if not answers or media is None:
        return
    media["examples"] = {
        name: {"summary": f"the real answer to the request example '{name}'", "value": value}
        for name, value in answers.items()
    }


def postprocess(spec: dict[str, Any]) -> dict[str, Any]:
    """Rewrite ``spec`` in place (problems, SSE events, answer examples) and return it."""
    _add_schemas(spec, Problem, SetpointEvent, StreamEnd, JointTrajectory)
    stored = _stored_examples()
    for path, ops in spec.get("paths", {}).items():
        for verb in _VERBS:
            op = ops.get(verb)
            if op is None:
                continue
            _errors(op)
            _sse(op)
            _table(path, op)
            if verb == "post":
                _answer_examples(path, op, stored)
    return spec


def install_openapi(app: FastAPI) -> None:
    """Make ``app.openapi()`` return the post-processed document (built once, then cached)."""

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = postprocess(
                get_openapi(
                    title=app.title,
                    version=app.version,
                    description=app.description,
                    routes=app.routes,
                )
            )
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
