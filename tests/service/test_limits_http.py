"""time_optimal and min_jerk over real HTTP: named examples, certificates, refusals."""

from __future__ import annotations

import httpx
import numpy as np
import pytest

from schemas.examples.trajectories import TRAJECTORY_EXAMPLES

pytestmark = pytest.mark.http

LIMITED = [
    k
    for k, v in TRAJECTORY_EXAMPLES.items()
    if v["value"]["method"] in ("time_optimal", "min_jerk")
]


def _limit_checks(body: dict) -> list[dict]:
    return [c for c in body["verification"]["checks"] if c["kind"] == "limit"]


@pytest.mark.parametrize("name", LIMITED)
def test_named_examples_answer_with_a_true_certificate(http: httpx.Client, name: str) -> None:
    request = TRAJECTORY_EXAMPLES[name]["value"]
    response = http.post("/v1/trajectories", json=request)
    assert response.status_code == 200, response.text
    body = response.json()
    assert body["verification"]["ok"] is True
    dof = len(request["waypoints"][0])
    quantities = [q for q in ("velocity", "acceleration", "jerk") if q in request["limits"]]
    checks = _limit_checks(body)
    assert sorted((c["quantity"], c["joint"]) for c in checks) == sorted(
        (q, j) for q in quantities for j in range(dof)
    )
    for c in checks:
        assert c["actual"] <= c["expected"] * (1 + 1e-9)
    assert body["duration"] == pytest.approx(body["breakpoints"][-1] - body["breakpoints"][0])


def test_ruckig_published_cases_over_http(http: httpx.Client) -> None:
    one = TRAJECTORY_EXAMPLES["time_optimal_jerk_limited"]["value"]
    assert http.post("/v1/trajectories", json=one).json()["duration"] == pytest.approx(
        3.1748021039, abs=1e-9
    )
    three = TRAJECTORY_EXAMPLES["time_optimal_goal_velocity"]["value"]
    body = http.post("/v1/trajectories", json=three).json()
    assert body["duration"] == pytest.approx(4.0, abs=1e-9)
    last = np.asarray(body["coefficients"][-1])  # (dof, K)
    h = body["breakpoints"][-1] - body["breakpoints"][-2]
    powers = h ** np.arange(last.shape[1])
    np.testing.assert_allclose(last @ powers, [1.0, -3.0, 2.0], atol=1e-9)


def test_too_short_duration_is_a_422_with_the_minimum(http: httpx.Client) -> None:
    request = {
        "method": "time_optimal",
        "waypoints": [[0.0, 0.0], [0.5, 1.0]],
        "durations": [2.0],
        "limits": {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0], "jerk": [1.0, 1.0]},
    }
    response = http.post("/v1/trajectories", json=request)
    assert response.status_code == 422
    assert response.headers["content-type"].startswith("application/problem+json")
    problem = response.json()
    assert problem["type"] == "/problems/infeasible"
    assert "joint 1" in problem["detail"]
    assert problem["minimum_duration"] == pytest.approx(3.1748021039, abs=1e-9)


def test_min_jerk_too_short_is_a_422_with_the_minimum(http: httpx.Client) -> None:
    request = {
        "method": "min_jerk",
        "waypoints": [[0.0], [1.0], [0.0]],
        "durations": [0.5, 0.5],
        "limits": {"velocity": [1.0], "acceleration": [1.0]},
    }
    problem = http.post("/v1/trajectories", json=request).json()
    assert problem["type"] == "/problems/infeasible"
    assert "joint 0" in problem["detail"]
    retry = dict(request, durations=[problem["minimum_duration"] / 2 * 1.002] * 2)
    response = http.post("/v1/trajectories", json=retry)
    assert response.status_code == 200, response.text
    assert response.json()["verification"]["ok"] is True


def test_unreachable_goal_velocity_names_the_joint(http: httpx.Client) -> None:
    request = {
        "method": "time_optimal",
        "waypoints": [[0.0, 0.0], [1.0, 1.0]],
        "velocities": [[0.0, 0.0], [0.0, 2.0]],
        "limits": {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0]},
    }
    response = http.post("/v1/trajectories", json=request)
    assert response.status_code == 422
    problem = response.json()
    assert problem["type"] == "/problems/infeasible"
    assert "joint 1" in problem["detail"] and "velocities[1][1]" in problem["detail"]


def test_objective_must_be_jerk_or_snap(http: httpx.Client) -> None:
    request = dict(TRAJECTORY_EXAMPLES["min_snap_given_times"]["value"], objective="crackle")
    response = http.post("/v1/trajectories", json=request)
    assert response.status_code == 422
    assert response.json()["type"] == "/problems/validation"


def test_min_snap_switch_is_the_snap_objective(http: httpx.Client) -> None:
    snap = dict(TRAJECTORY_EXAMPLES["min_snap_given_times"]["value"])
    assert snap["objective"] == "snap"
    jerk = {k: v for k, v in snap.items() if k != "objective"}
    by_objective = http.post("/v1/trajectories", json=snap).json()
    for alias in (
        {"min_snap": True},
        {"objective": "min_snap"},
        {"objective": "snap", "min_snap": True},
    ):
        answer = http.post("/v1/trajectories", json=dict(jerk, **alias)).json()
        assert answer["coefficients"] == by_objective["coefficients"], alias
        assert len(answer["coefficients"][0][0]) == 8  # degree 7
    plain = http.post("/v1/trajectories", json=dict(jerk, min_snap=False)).json()
    assert len(plain["coefficients"][0][0]) == 6  # degree 5: minimum jerk
    conflict = http.post("/v1/trajectories", json=dict(snap, min_snap=False))
    assert conflict.status_code == 422
    problem = conflict.json()
    assert problem["type"] == "/problems/validation"
    assert "min_snap" in problem["detail"] and "'snap'" in problem["detail"]


def test_path_duration_too_short_is_a_422_with_the_minimum(http: httpx.Client) -> None:
    request = dict(TRAJECTORY_EXAMPLES["time_optimal_through_waypoints"]["value"])
    fastest = http.post("/v1/trajectories", json=request).json()["duration"]
    request["durations"] = [fastest / 4] * (len(request["waypoints"]) - 1)
    problem = http.post("/v1/trajectories", json=request).json()
    assert problem["type"] == "/problems/infeasible"
    assert problem["minimum_duration"] == pytest.approx(fastest, rel=1e-12)
    assert f"joint {problem['joint']}" in problem["detail"]
