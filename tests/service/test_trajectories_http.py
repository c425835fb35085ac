"""POST /v1/trajectories over real HTTP: answers, certificates and bad input."""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest

from tests._problems import assert_problem as _problem

pytestmark = pytest.mark.http

GOOD: dict[str, Any] = {"method": "cubic", "waypoints": [[15.0], [75.0]], "times": [0.0, 3.0]}


def test_cubic_course_example(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json={**GOOD, "sample_rate": 2})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["dof"] == 1 and body["duration"] == 3.0
    assert body["breakpoints"] == [0.0, 3.0]
    c = body["coefficients"][0][0]
    assert c[:3] == pytest.approx([15.0, 0.0, 20.0]) and c[3] == pytest.approx(-40 / 9)
    assert body["verification"]["ok"] is True
    assert body["samples"]["t"] == [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    assert body["samples"]["position"][-1] == [pytest.approx(75.0)]
    assert body["diagnostics"]["solver"]


def _raw(http: httpx.Client, text: str) -> httpx.Response:
    return http.post(
        "/v1/trajectories", content=text.encode(), headers={"content-type": "application/json"}
    )


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_numbers_are_422(http: httpx.Client, token: str) -> None:
    body = _problem(_raw(http, json.dumps(GOOD).replace("75.0", token)), 422, "validation")
    assert body["errors"][0]["loc"] == ["body", "waypoints", 1, 0]
    assert "finite" in body["detail"]


@pytest.mark.parametrize(
    ("patch", "loc_part"),
    [
        ({"waypoints": [["15"], [75.0]]}, "waypoints"),
        ({"waypoints": [[True], [75.0]]}, "waypoints"),
        ({"times": [0.0, "3"]}, "times"),
        ({"colour": "red"}, "colour"),
        ({"method": "spline9"}, "method"),
        ({"waypoints": [[1.0]]}, "waypoints"),
        ({"waypoints": [[1.0] * 17, [2.0] * 17]}, "waypoints"),
        ({"waypoints": [[0.0]] * 1001, "times": None, "durations": [1.0] * 1000}, "waypoints"),
        ({"waypoints": [[1e7], [0.0]]}, "waypoints"),
        ({"durations": [5e-324], "times": None}, "durations"),
        ({"sample_rate": -1.0}, "sample_rate"),
        ({"limits": {"velocity": [0.0]}}, "limits"),
    ],
)
def test_schema_violations_name_the_field(
    http: httpx.Client, patch: dict[str, Any], loc_part: str
) -> None:
    request = {**GOOD, **patch}
    request = {k: v for k, v in request.items() if v is not None}
    body = _problem(http.post("/v1/trajectories", json=request), 422, "validation")
    assert any(loc_part in map(str, e["loc"]) for e in body["errors"]), body


@pytest.mark.parametrize(
    ("patch", "loc"),
    [
        ({"waypoints": [[15.0], [75.0, 1.0]]}, ["body", "waypoints", 1]),
        ({"times": [0.0, 0.0]}, ["body", "times", 1]),
        ({"times": [0.0, 1.0, 2.0]}, ["body", "times"]),
        ({"limits": {"velocity": [1.0, 2.0]}}, ["body", "limits", "velocity"]),
        ({"velocities": [[0.0], [0.0], [0.0]]}, ["body", "velocities"]),
    ],
)
def test_inconsistent_input_names_the_field(
    http: httpx.Client, patch: dict[str, Any], loc: list[Any]
) -> None:
    body = _problem(http.post("/v1/trajectories", json={**GOOD, **patch}), 422, "validation")
    assert body["errors"][0]["loc"] == loc, body


def test_equal_times_message(http: httpx.Client) -> None:
    body = _problem(
        http.post("/v1/trajectories", json={**GOOD, "times": [1.0, 1.0]}), 422, "validation"
    )
    assert "strictly increasing" in body["detail"] and "times[1]" in body["detail"]


def test_truncated_and_non_json_bodies(http: httpx.Client) -> None:
    _problem(_raw(http, json.dumps(GOOD)[:-7]), 422, "validation")
    _problem(_raw(http, ""), 422, "validation")
    r = http.post(
        "/v1/trajectories", content=b"method=cubic", headers={"content-type": "text/plain"}
    )
    assert 400 <= r.status_code < 500
    assert r.headers["content-type"].startswith("application/problem+json")


def test_too_many_samples_is_413(http: httpx.Client) -> None:
    body = _problem(
        http.post("/v1/trajectories", json={**GOOD, "times": [0.0, 30000.0], "sample_rate": 100.0}),
        413,
        "too-large",
    )
    assert body["limit"] == 200_000
    assert body["errors"][0]["loc"] == ["body", "sample_rate"]


def test_huge_body_is_413(http: httpx.Client) -> None:
    blob = json.dumps({**GOOD, "pad": "x" * (5 * 1024 * 1024)})
    r = _raw(http, blob)
    assert r.status_code == 413
    assert r.headers["content-type"].startswith("application/problem+json")


def test_limit_violation_is_infeasible_with_minimum(http: httpx.Client) -> None:
    body = _problem(
        http.post("/v1/trajectories", json={**GOOD, "limits": {"velocity": [20.0]}}),
        422,
        "infeasible",
    )
    assert body["minimum_duration"] == pytest.approx(4.5)
    assert body["errors"][0]["loc"] == ["body", "limits", "velocity", 0]


def test_server_keeps_serving_after_bad_input(http: httpx.Client) -> None:
    for text in ["{", "[]", "null", '{"method": 1}', json.dumps(GOOD).replace("75.0", "NaN")]:
        r = _raw(http, text)
        assert 400 <= r.status_code < 500, (text, r.status_code)
    assert http.get("/livez").status_code == 200
    assert http.post("/v1/trajectories", json=GOOD).status_code == 200


def test_huge_chunked_body_is_413(http: httpx.Client) -> None:
    def chunks():  # type: ignore[no-untyped-def]
        yield b'{"method": "cubic", "pad": "'
        for _ in range(80):
            yield b"x" * 65536
        yield b'"}'

    r = http.post(
        "/v1/trajectories", content=chunks(), headers={"content-type": "application/json"}
    )
    assert r.status_code == 413
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["type"] == "/problems/too-large"
