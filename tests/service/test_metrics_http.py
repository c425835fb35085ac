"""``GET /metrics`` over real HTTP: counts, latency, pool, failures, bounded labels."""

from __future__ import annotations

import httpx
import pytest

from service.pool import available_cores
from tests._metrics import metric, series

pytestmark = pytest.mark.http

GOOD = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}
POST_200 = {"method": "POST", "route": "/v1/trajectories", "status": "200"}


def test_metrics_is_prometheus_text(http: httpx.Client) -> None:
    r = http.get("/metrics")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/plain")
    assert "# TYPE waypath_http_requests_total counter" in r.text
    assert "# TYPE waypath_http_request_duration_seconds histogram" in r.text


def test_a_request_is_counted_and_timed_once(http: httpx.Client) -> None:
    count = metric(http, "waypath_http_requests_total", **POST_200)
    timed = metric(http, "waypath_http_request_duration_seconds_count", **POST_200)
    assert http.post("/v1/trajectories", json=GOOD).status_code == 200
    assert metric(http, "waypath_http_requests_total", **POST_200) == count + 1
    assert metric(http, "waypath_http_request_duration_seconds_count", **POST_200) == timed + 1
    inf_bucket = metric(http, "waypath_http_request_duration_seconds_bucket", le="+Inf", **POST_200)
    assert inf_bucket == timed + 1


def test_labels_are_route_templates_not_raw_paths(http: httpx.Client) -> None:
    for k in range(5):
        assert http.get(f"/v1/trajectories/raw-id-{k}").status_code == 404
        assert http.get(f"/nowhere/{k}").status_code == 404
    routes = {lab.get("route") for name, lab, _ in series(http) if "route" in lab}
    assert "/v1/trajectories/{trajectory_id}" in routes
    assert "unmatched" in routes
    assert not any("raw-id" in r or "nowhere" in r for r in routes if r)
    labels = {"method": "GET", "route": "/v1/trajectories/{trajectory_id}", "status": "404"}
    assert metric(http, "waypath_http_requests_total", **labels) >= 5


def test_planner_failures_are_counted_by_problem_type(http: httpx.Client) -> None:
    before = metric(http, "waypath_solver_failures_total", type="infeasible")
    limited = {**GOOD, "limits": {"velocity": [0.1]}}  # a 1 s cubic over 1 rad peaks at 1.5
    r = http.post("/v1/trajectories", json=limited)
    assert r.json()["type"] == "/problems/infeasible"
    assert metric(http, "waypath_solver_failures_total", type="infeasible") == before + 1


def test_planner_pool_gauges(http: httpx.Client) -> None:
    assert metric(http, "waypath_planner_slots") == available_cores()  # planner_workers = 0
    assert metric(http, "waypath_planner_in_flight") == 0
    assert metric(http, "waypath_planner_queued") == 0
