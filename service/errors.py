"""RFC 9457 problem documents: the one place where errors become HTTP answers.

Every :class:`solvers.WaypathError` subclass maps to exactly one problem type;
FastAPI's own validation errors and HTTP errors are rewritten in the same shape,
so a client sees ``application/problem+json`` for every failure, never a 500
for bad input (a NaN in the body included).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from schemas import Problem
from service.request_id import current_request_id
from solvers import errors as solver_errors

__all__ = [
    "PROBLEM_MEDIA_TYPE",
    "PROBLEM_RESPONSES",
    "NotFound",
    "Overloaded",
    "ProblemResponse",
    "body_too_large",
    "install_error_handlers",
    "problem",
    "problem_responses",
    "unsupported_media_type",
]

log = logging.getLogger("waypath.errors")

PROBLEM_MEDIA_TYPE = "application/problem+json"


class Overloaded(solver_errors.WaypathError):
    """The service has no free worker for the request (raised by the planner pool)."""


#: exception class -> (slug, HTTP status, title). Most specific classes first.
_PROBLEM_TYPES: list[tuple[type[solver_errors.WaypathError], str, int, str]] = [
    (solver_errors.InvalidInput, "validation", 422, "The request is not valid"),
    (solver_errors.Infeasible, "infeasible", 422, "The request cannot be met"),
    (solver_errors.NoPath, "no-path", 422, "No collision-free path"),
    (solver_errors.StartInCollision, "start-in-collision", 422, "The start is in collision"),
    (solver_errors.GoalInCollision, "goal-in-collision", 422, "The goal is in collision"),
    (solver_errors.SolverTimeout, "solver-timeout", 422, "The solver ran out of time"),
    (solver_errors.SolverFailed, "infeasible", 422, "The solver found no solution"),
    (solver_errors.TooLarge, "too-large", 413, "The request is too large"),
    (Overloaded, "overloaded", 503, "The service is overloaded"),
    (solver_errors.VerificationFailed, "verification-failed", 422, "The answer failed its check"),
]

_HTTP_SLUGS = {
    404: ("not-found", "Not found"),
    405: ("method-not-allowed", "Method not allowed"),
    413: ("too-large", "The request is too large"),
    415: ("unsupported-media-type", "Unsupported media type"),
}


def problem_responses(
    *statuses: int, notes: Mapping[int, str] | None = None
) -> dict[int | str, dict[str, object]]:
    """The OpenAPI ``responses`` of a route that can answer the problems of ``statuses``.

    Each status is described by the titles of the problem types above that use
    it (404: not found); ``notes`` (``{404: "No program with this id"}``) replace
    the description of one status for one route. The one table every route uses.
    """
    out: dict[int | str, dict[str, object]] = {}
    for status in statuses:
        titles = [title for _, _, code, title in _PROBLEM_TYPES if code == status]
        if status in _HTTP_SLUGS:
            titles = titles or [_HTTP_SLUGS[status][1]]
        described = (notes or {}).get(status) or "; ".join(dict.fromkeys(titles)) or "Problem"
        out[status] = {"model": Problem, "description": described}
    return out


class NotFound(Exception):
    """A stored resource (trajectory, program) that does not exist: a 404 ``not-found``."""

    def __init__(self, resource: str, identifier: str) -> None:
        self.resource = resource
        self.identifier = identifier
        self.loc = ("path", f"{resource}_id")
        super().__init__(f"no {resource} with id {identifier!r}")


class ProblemResponse(JSONResponse):
    """A JSON response with the problem media type."""

    media_type = PROBLEM_MEDIA_TYPE


#: The problems of a planning route: 413 size caps, 422 refusals and failed checks, 503 overload.
PROBLEM_RESPONSES = problem_responses(413, 422, 503)


def _clean(value: object) -> object:
    """Make a value JSON-safe: non-finite floats become strings, containers recurse."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if value is None or isinstance(value, str | int | float | bool):
        return value
    return str(value)


def problem(
    slug: str,
    status: int,
    title: str,
    detail: str,
    errors: Sequence[tuple[Sequence[str | int], str]] = (),
    extras: dict[str, Any] | None = None,
) -> ProblemResponse:
    """Build a problem response; ``extras`` become extension members."""
    body: dict[str, Any] = {
        "type": f"/problems/{slug}",
        "title": title,
        "status": status,
        "detail": detail,
        "errors": [{"loc": list(loc), "msg": msg} for loc, msg in errors],
    }
    request_id = current_request_id()
    if request_id is not None:
        body["request_id"] = request_id
    for key, value in (extras or {}).items():
        if key not in body:
            body[key] = _clean(value)
    return ProblemResponse(status_code=status, content=_clean(body))


def body_too_large(limit: int) -> ProblemResponse:
    """The 413 answer for a request body over ``limit`` bytes (``max_body_bytes``)."""
    detail = f"The request body exceeds the limit of {limit} bytes (max_body_bytes)"
    return problem(
        "too-large", 413, "The request is too large", detail, [(["body"], detail)], {"limit": limit}
    )


def unsupported_media_type(content_type: str) -> ProblemResponse:
    """The 415 answer for a request body that is not JSON."""
    detail = f"Content-Type {content_type!r} is not supported; send application/json"
    return problem(
        "unsupported-media-type",
        415,
        "Unsupported media type",
        detail,
        [(["header", "content-type"], detail)],
        {"content_type": content_type},
    )


def _wire_loc(loc: Sequence[str | int]) -> list[str | int]:
    """A solver ``loc`` on the wire: body fields get ``body``; query, path, header keep theirs."""
    if loc and loc[0] in ("query", "path", "header"):
        return list(loc)
    return ["body", *loc]


def _describe_input(value: object) -> str:
    text = repr(_clean(value)) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _validation_errors(exc: RequestValidationError) -> list[tuple[list[str | int], str]]:
    out: list[tuple[list[str | int], str]] = []
    for err in exc.errors():
        loc = [p if isinstance(p, int | str) else str(p) for p in err.get("loc", ())]
        msg = str(err.get("msg", "invalid"))
        if "input" in err and err.get("type") not in {"missing", "json_invalid"}:
            value = err["input"]
            if not isinstance(value, dict | list) or len(str(value)) <= 60:
                msg = f"{msg} (got {_describe_input(value)})"
        out.append((loc, msg))
    return out


def _loc_text(loc: Sequence[str | int]) -> str:
    parts = [str(p) for p in loc if p != "body"]
    return ".".join(parts) if parts else "body"


def _problem_type(exc: solver_errors.WaypathError) -> tuple[str, int, str]:
    for cls, slug, status, title in _PROBLEM_TYPES:
        if isinstance(exc, cls):
            return slug, status, title
    return "error", 422, "The request failed"


def install_error_handlers(app: FastAPI) -> None:
    """Register the problem handlers on ``app``."""

    @app.exception_handler(solver_errors.WaypathError)
    async def _waypath_error(request: Request, exc: solver_errors.WaypathError) -> ProblemResponse:
        slug, status, title = _problem_type(exc)
        request.app.state.metrics.solver_failure(slug)
        errors = [(_wire_loc(loc), msg) for loc, msg in exc.errors]
        answer = problem(slug, status, title, exc.detail, errors, exc.extras)
        if status == 503 and "retry_after" in exc.extras:  # overloaded: when to come back
            answer.headers["Retry-After"] = str(exc.extras["retry_after"])
        return answer

    @app.exception_handler(NotFound)
    async def _not_found(request: Request, exc: NotFound) -> ProblemResponse:
        detail = str(exc)
        extras = {"resource": exc.resource, "id": exc.identifier}
        return problem("not-found", 404, "Not found", detail, [(exc.loc, detail)], extras)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> ProblemResponse:
        errors = _validation_errors(exc)
        if errors:
            first_loc, first_msg = errors[0]
            detail = f"{_loc_text(first_loc)}: {first_msg}"
            if len(errors) > 1:
                detail += f" (and {len(errors) - 1} more error(s))"
        else:
            detail = "The request is not valid"
        return problem("validation", 422, "The request is not valid", detail, errors)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> ProblemResponse:
        slug, title = _HTTP_SLUGS.get(exc.status_code, ("http-error", "HTTP error"))
        detail = str(exc.detail) if exc.detail else title
        if exc.status_code == 413:
            return body_too_large(request.app.state.settings.max_body_bytes)
        answer = problem(slug, exc.status_code, title, detail)
        answer.headers.update(exc.headers or {})  # a 405 keeps its Allow header
        return answer

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> ProblemResponse:
        log.exception("unexpected error on %s %s", request.method, request.url.path)
        return problem("internal", 500, "Internal error", "An unexpected error occurred")
