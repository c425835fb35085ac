"""Every registered path method: a working named example, a docs section, its own fields.

Parametrized over :data:`solvers.paths.PATH_METHODS`: adding a method without an
example on ``/v1/paths`` and ``/v1/plans``, or a section in ``docs/paths.md``,
fails here; so does a method that silently accepts a field it does not read.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import httpx
import pytest

from solvers.paths.registry import METHOD_FIELDS, PATH_METHODS, fields_text, option_names
from tests.schemas.test_paths_registry import builtin_methods

pytestmark = pytest.mark.http

DOCS = (Path(__file__).resolve().parents[2] / "docs" / "paths.md").read_text()
METHODS = builtin_methods()
#: A value of each method-specific field that the request model accepts.
FIELD_VALUES: dict[str, Any] = {
    "resolution": 0.5,
    "connectivity": 4,
    "corner_cutting": True,
    "theta_slices": 16,
    "costs": [[1.0]],
}


def _examples(spec: dict[str, Any], path: str) -> dict[str, dict[str, Any]]:
    content = spec["paths"][path]["post"]["requestBody"]["content"]["application/json"]
    examples: dict[str, dict[str, Any]] = content["examples"]
    return examples


def _first_example(http: httpx.Client, path: str, method: str) -> dict[str, Any]:
    examples = _examples(http.get("/openapi.json").json(), path)
    own = [e for e in examples.values() if e["value"]["method"] == method]
    assert own, f"POST {path} has no named example for method {method!r}"
    return own[0]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("path", ["/v1/paths", "/v1/plans"])
def test_every_method_has_a_working_named_example(
    http: httpx.Client, method: str, path: str
) -> None:
    example = _first_example(http, path, method)
    assert fields_text(PATH_METHODS.info(method)) in example["description"]
    r = http.post(path, json=example["value"])
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["method"] == method and body["verification"]["ok"] is True


@pytest.mark.parametrize("method", METHODS)
def test_every_method_has_a_docs_section(method: str) -> None:
    assert f'(`method: "{method}"`)' in DOCS


def test_the_operation_lists_every_method_with_its_fields(http: httpx.Client) -> None:
    spec = http.get("/openapi.json").json()
    for path in ("/v1/paths", "/v1/plans"):
        description = spec["paths"][path]["post"]["description"]
        for method in METHODS:
            info = PATH_METHODS.info(method)
            assert f"`{method}`: {info.summary}" in description
            assert fields_text(info) in description


def _foreign_option(method: str) -> str:
    mine = set(option_names(PATH_METHODS.info(method)))
    return next(o for m in METHODS for o in option_names(PATH_METHODS.info(m)) if o not in mine)


@pytest.mark.parametrize("method", METHODS)
def test_a_field_the_method_does_not_read_is_refused(http: httpx.Client, method: str) -> None:
    value = _first_example(http, "/v1/paths", method)["value"]
    info = PATH_METHODS.info(method)
    patches: list[tuple[dict[str, Any], list[str]]] = [
        ({field: FIELD_VALUES[field]}, [field])
        for field in METHOD_FIELDS
        if field != "options" and field not in info.fields
    ]
    option = _foreign_option(method)
    patches.append(({"options": {option: 1}}, ["options", option]))
    for patch, loc in patches:
        r = http.post("/v1/paths", json={**value, **patch})
        assert r.status_code == 422, (patch, r.text)
        problem = r.json()
        assert problem["type"] == "/problems/validation"
        name = ".".join(loc)
        assert name in problem["detail"] and repr(method) in problem["detail"], problem
        assert problem["errors"][0]["loc"] == ["body", *loc]
        assert problem["method"] == method and problem["field"] == name


@pytest.mark.parametrize("method", METHODS)
def test_a_field_set_to_null_or_an_empty_options_is_not_a_refusal(
    http: httpx.Client, method: str
) -> None:
    value = _first_example(http, "/v1/paths", method)["value"]
    patch: dict[str, Any] = {"options": value.get("options", {})}
    if "resolution" not in value:
        patch["resolution"] = None
    r = http.post("/v1/paths", json={**value, **patch})
    assert r.status_code == 200, r.text
