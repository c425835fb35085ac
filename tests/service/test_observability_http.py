"""Logs and metrics of real servers: JSON lines with request ids; counts right with 2 workers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests._metrics import metric
from tests._server import running_server

pytestmark = pytest.mark.http

CUBIC = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}


def _lines(log: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in log.read_text().splitlines() if line.strip()]


def test_one_json_line_per_request_with_its_id_and_planner_status(tmp_path: Path) -> None:
    log = tmp_path / "u.log"
    env = {"WAYPATH_TEST_FAULTS": "true", "WAYPATH_PLANNER_WORKERS": "1"}
    with (
        running_server(tmp_path / "l.sqlite3", log, **env) as base,
        httpx.Client(base_url=base, timeout=60) as client,
    ):
        ok = client.post("/v1/trajectories", json=CUBIC, headers={"X-Request-ID": "plan-1"})
        assert ok.status_code == 200 and ok.headers["x-request-id"] == "plan-1"
        raised = client.post("/v1/_faults/raise", headers={"X-Request-ID": "boom-1"})
        assert raised.status_code == 500 and raised.json()["request_id"] == "boom-1"
        secret = client.get("/livez", headers={"X-Request-ID": "x" * 500})
        assert len(secret.headers["x-request-id"]) == 32  # an unusable id is replaced
    lines = _lines(log)  # every line is one JSON object (json.loads raises otherwise)
    requests = [line for line in lines if line["event"] == "request"]
    plan = next(line for line in requests if line.get("request_id") == "plan-1")
    assert plan["method"] == "POST" and plan["route"] == "/v1/trajectories"
    assert plan["status"] == 200 and plan["planner_status"] == "ok"
    assert plan["planner_seconds"] >= 0 and plan["duration_ms"] > 0
    boom = [line for line in lines if line.get("request_id") == "boom-1"]
    assert [line["event"] for line in boom] == ["planner-raised", "request"]
    assert "RuntimeError" in boom[0]["trace"]
    assert not any("Traceback" in json.dumps(line) for line in lines if line not in boom)


def test_counts_are_right_with_two_uvicorn_workers(tmp_path: Path) -> None:
    folder = tmp_path / "prometheus"
    folder.mkdir()
    env = {"PROMETHEUS_MULTIPROC_DIR": str(folder), "WAYPATH_PLANNER_WORKERS": "1"}
    with (
        running_server(tmp_path / "m.sqlite3", tmp_path / "m.log", "--workers", "2", **env) as base,
        httpx.Client(base_url=base, timeout=60) as client,
    ):
        for _ in range(120):
            answer = client.get("/livez", headers={"Connection": "close"})
            assert answer.status_code == 200
        for _ in range(6):
            with httpx.Client(base_url=base, timeout=60) as fresh:  # a new connection each
                count = metric(fresh, "waypath_http_requests_total", route="/livez", status="200")
                slots = metric(fresh, "waypath_planner_slots")
            assert count == 120
            assert slots == 2  # one planner process behind each of the two workers
