"""POST /v1/trajectories/cartesian and /track over real HTTP."""

from __future__ import annotations

import json
import math
from typing import Any

import httpx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from schemas.examples.cartesian import CARTESIAN_EXAMPLES, TRACK_EXAMPLES
from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from tests._problems import assert_problem

pytestmark = pytest.mark.http

CARTESIAN = "/v1/trajectories/cartesian"
TRACK = "/v1/trajectories/track"
LINE: dict[str, Any] = {
    "robot": {"preset": "planar_2r"},
    "start": [0.3, 1.2],
    "goal": {"position": [1.2, 0.9]},
    "segments": 4,
}
CONVEYOR: dict[str, Any] = TRACK_EXAMPLES["planar_2r_conveyor"]["value"]


def _poly(body: dict[str, Any], t: float, derivative: int = 0) -> np.ndarray:
    """Evaluate the answer's piecewise polynomial from the JSON alone."""
    b = np.array(body["breakpoints"])
    m = min(max(int(np.searchsorted(b, t, side="right")) - 1, 0), b.size - 2)
    c = np.array(body["coefficients"][m])
    poly = [np.polynomial.Polynomial(row).deriv(derivative) for row in c]
    return np.array([p(t - b[m]) for p in poly])


@pytest.mark.parametrize("name", sorted(CARTESIAN_EXAMPLES))
def test_cartesian_examples(http: httpx.Client, name: str) -> None:
    r = http.post(CARTESIAN, json=CARTESIAN_EXAMPLES[name]["value"])
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    assert body["breakpoints"][0] == 0.0
    dev = body["cartesian_deviation"]
    assert dev["max"] <= dev["bound"]
    kinds = {(c["kind"], c["quantity"]) for c in body["verification"]["checks"]}
    assert ("feasibility", "cartesian_deviation") in kinds
    assert ("via", "hand_position") in kinds
    assert ("limit", "velocity") in kinds and ("limit", "position_upper") in kinds


@pytest.mark.parametrize("name", sorted(TRACK_EXAMPLES))
def test_track_examples(http: httpx.Client, name: str) -> None:
    r = http.post(TRACK, json=TRACK_EXAMPLES[name]["value"])
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    assert 0 < body["meeting_time"] < body["duration"]
    kinds = {(c["kind"], c["quantity"]) for c in body["verification"]["checks"]}
    assert {("boundary", "hand_position"), ("boundary", "hand_velocity")} <= kinds
    assert ("feasibility", "tracking_distance") in kinds


def test_planar_line_from_json_alone(http: httpx.Client) -> None:
    body = http.post(CARTESIAN, json={**LINE, "sample_rate": 10}).json()
    p0 = np.array([math.cos(0.3) + math.cos(1.5), math.sin(0.3) + math.sin(1.5)])
    goal = np.array([1.2, 0.9])
    for k, t in enumerate(body["breakpoints"]):
        q = _poly(body, t)
        hand = np.array([math.cos(q[0]) + math.cos(q.sum()), math.sin(q[0]) + math.sin(q.sum())])
        assert hand == pytest.approx(p0 + k / 4 * (goal - p0), abs=1e-9)
    assert body["via_points"]["count"] == 5
    assert body["samples"]["t"][-1] == body["breakpoints"][-1]
    assert len(body["samples"]["position"][0]) == 2


def test_conveyor_meeting_from_json_alone(http: httpx.Client) -> None:
    body = http.post(TRACK, json=CONVEYOR).json()
    t = body["meeting_time"]
    q, qd = _poly(body, t), _poly(body, t, 1)
    hand = np.array([math.cos(q[0]) + math.cos(q.sum()), math.sin(q[0]) + math.sin(q.sum())])
    part = np.array(CONVEYOR["target"]["position"]) + t * np.array(CONVEYOR["target"]["velocity"])
    assert hand == pytest.approx(part, abs=1e-9)
    jac = np.array(
        [
            [-math.sin(q[0]) - math.sin(q.sum()), -math.sin(q.sum())],
            [math.cos(q[0]) + math.cos(q.sum()), math.cos(q.sum())],
        ]
    )
    assert jac @ qd == pytest.approx(CONVEYOR["target"]["velocity"], abs=1e-9)


def test_singular_line_is_422_with_where(http: httpx.Client) -> None:
    q2 = math.acos((1.44 - 2.0) / 2.0)
    body = assert_problem(
        http.post(
            CARTESIAN, json={**LINE, "start": [-q2 / 2, q2], "goal": {"position": [-1.2, 0.0]}}
        ),
        422,
        "infeasible",
    )
    assert "singular" in body["detail"] and 0 < body["s"] < 0.5
    assert len(body["point"]) == 2 and body["manipulability"] < body["min_manipulability"]


def test_unreachable_goal_is_422(http: httpx.Client) -> None:
    body = assert_problem(
        http.post(CARTESIAN, json={**LINE, "goal": {"position": [3.1, 0.0]}}), 422, "infeasible"
    )
    assert "3.1 m from the base; the arm reaches at most 2 m" in body["detail"]


@pytest.mark.parametrize(
    ("patch", "status", "slug", "text"),
    [
        ({"robot": {"preset": "r2d2"}}, 422, "validation", "preset"),
        ({"robot": {"wheels": 4}}, 422, "validation", "preset"),
        ({"robot": {"links": [1.0, -1.0]}}, 422, "validation", "links"),
        ({"start": [0.3]}, 422, "validation", "start has 1 joint values"),
        ({"start": [0.3, "1.2"]}, 422, "validation", "start"),
        ({"goal": {"position": [1.0, 0.5, 0.2]}}, 422, "validation", "needs 2"),
        ({"goal": {"position": [1.0, 0.5], "orientation": 0.2}}, 422, "validation", "orientation"),
        (
            {"goal": {"position": [1.0, 0.5], "orientation": [1, 0, 0, 0]}},
            422,
            "validation",
            "angle",
        ),
        ({"segments": 0}, 422, "validation", "segments"),
        ({"tolerance": 1e-3}, 422, "validation", "either segments or tolerance"),
        ({"limits": {"velocity": [1.0]}}, 422, "validation", "limits.velocity has 1 entries"),
        ({"start": [0.3, 4.0]}, 422, "infeasible", "outside joint 1's position limits"),
        ({"colour": "red"}, 422, "validation", "colour"),
        ({"segments": None, "tolerance": 1e-7, "max_points": 4}, 413, "too-large", "max_points"),
    ],
)
def test_bad_cartesian_input_is_aassert_problem(
    http: httpx.Client, patch: dict[str, Any], status: int, slug: str, text: str
) -> None:
    body = assert_problem(http.post(CARTESIAN, json={**LINE, **patch}), status, slug)
    assert text in json.dumps(body)


def test_bad_spatial_input(http: httpx.Client) -> None:
    ur = CARTESIAN_EXAMPLES["ur5e_line"]["value"]
    quat = {**ur, "goal": {"position": [-0.43, -0.03, 0.25], "orientation": [0.9, 0.1, 0, 0]}}
    assert (
        "unit quaternion"
        in assert_problem(http.post(CARTESIAN, json=quat), 422, "validation")["detail"]
    )
    prismatic = {
        "robot": {"dh": [{"a": 0.4}, {"joint": "prismatic"}]},
        "start": [0.0, 0.1],
        "goal": {"position": [0.3, 0.1, 0.2]},
    }
    body = assert_problem(http.post(CARTESIAN, json=prismatic), 422, "validation")
    assert "prismatic" in body["detail"]


@pytest.mark.parametrize("token", ["NaN", "Infinity"])
def test_non_finite_is_422(http: httpx.Client, token: str) -> None:
    text = json.dumps(LINE).replace("1.2]", f"{token}]", 1)
    r = http.post(CARTESIAN, content=text.encode(), headers={"content-type": "application/json"})
    assert_problem(r, 422, "validation")


@pytest.mark.parametrize(
    ("patch", "slug", "text"),
    [
        (
            {"target": {"position": [1.5, -0.8], "velocity": [0.0, 0.1, 0.0]}},
            "validation",
            "velocity",
        ),
        (
            {"target": {"position": [3.0, -0.8], "velocity": [0.0, 0.1]}, "max_meeting_time": 2.0},
            "infeasible",
            "no meeting time",
        ),
        ({"tracking_time": 0.0}, "validation", "tracking_time"),
        ({"tracking_time": 500.0, "knot_interval": 0.001}, "too-large", "knots"),
    ],
)
def test_bad_track_input_is_aassert_problem(
    http: httpx.Client, patch: dict[str, Any], slug: str, text: str
) -> None:
    r = http.post(TRACK, json={**CONVEYOR, **patch})
    assert 400 <= r.status_code < 500
    body = assert_problem(r, r.status_code, slug)
    assert text in json.dumps(body)


TOOL: dict[str, Any] = TRAJECTORY_EXAMPLES["cubic_tool_velocities"]["value"]


def test_cubic_with_tool_velocities(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json=TOOL)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    q, qd = _poly(body, 1.0), _poly(body, 1.0, 1)
    jac = np.array(
        [
            [-math.sin(q[0]) - math.sin(q.sum()), -math.sin(q.sum())],
            [math.cos(q[0]) + math.cos(q.sum()), math.cos(q.sum())],
        ]
    )
    assert jac @ qd == pytest.approx([0.1, -0.25], abs=1e-9)
    assert _poly(body, 0.0, 1) == pytest.approx([0, 0], abs=1e-12)
    tool = [c for c in body["verification"]["checks"] if c["quantity"] == "tool_velocity"]
    assert len(tool) == 3 and all(c["ok"] for c in tool)


@pytest.mark.parametrize(
    ("patch", "text"),
    [
        ({"robot": None}, "needs robot"),
        ({"tool_velocities": None}, "needs tool_velocities"),
        ({"method": "quintic"}, "works with method = 'cubic'"),
        ({"tool_velocities": [None, None, None]}, "same length"),
        ({"tool_velocities": [None, [0.1, 0.0]]}, "expected 3"),
        ({"velocities": [[0, 0], [0, 0], [0, 0]]}, "leave velocities out"),
        ({"waypoints": [[0.3, 1.2], [0.5, 0.0], [0.8, 0.7]]}, "singular configuration"),
        ({"waypoints": [[0.3], [0.5], [0.8]]}, "waypoints have 1 joints; planar_2r has 2"),
    ],
)
def test_bad_tool_velocity_requests(http: httpx.Client, patch: dict[str, Any], text: str) -> None:
    r = http.post("/v1/trajectories", json={**TOOL, **patch})
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert text in r.json()["detail"]


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-10, 10),
    st.floats(-5, 5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=4),
)
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=4), max_leaves=12)
line_fields = st.sampled_from(
    [
        "robot",
        "start",
        "goal",
        "segments",
        "tolerance",
        "timing",
        "limits",
        "min_manipulability",
        "max_points",
        "sample_rate",
        "strict",
        "extra",
    ]
)


@settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.dictionaries(line_fields, values, max_size=3))
def test_random_cartesian_bodies_never_break_the_server(
    http: httpx.Client, patch: dict[str, Any]
) -> None:
    text = json.dumps({**LINE, **patch}, allow_nan=True)
    r = http.post(CARTESIAN, content=text.encode(), headers={"content-type": "application/json"})
    assert r.status_code < 500, r.text
    if r.status_code >= 400:
        assert r.headers["content-type"].startswith("application/problem+json")
    else:
        assert r.json()["verification"]["ok"] is True


@settings(max_examples=12, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.lists(st.floats(-2.5, 2.5), min_size=2, max_size=2),
    st.lists(st.floats(-0.5, 0.5), min_size=2, max_size=2),
)
def test_random_conveyors_give_answers_or_clean_refusals(
    http: httpx.Client, position: list[float], velocity: list[float]
) -> None:
    body = {
        **CONVEYOR,
        "target": {"position": position, "velocity": velocity},
        "max_meeting_time": 4.0,
        "tracking_time": 0.5,
    }
    r = http.post(TRACK, json=body)
    assert r.status_code in (200, 422), r.text
    if r.status_code == 200:
        assert r.json()["verification"]["ok"] is True
    else:
        assert r.json()["type"] in ("/problems/infeasible", "/problems/validation")


def test_stored_cartesian_answer_comes_back(http: httpx.Client) -> None:
    r = http.post(CARTESIAN, params={"store": "true"}, json=LINE)
    assert r.is_success, r.text
    body = r.json()
    assert body["id"]
    again = http.get(f"/v1/trajectories/{body['id']}")
    assert again.status_code == 200, again.text
    assert again.json()["coefficients"] == body["coefficients"]
