"""Logs and metrics of real servers: JSON lines with request ids; counts right with 2 workers."""

from __future__ import annotations

import json
import socket
import time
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


def _open_stream(base: str, path: str) -> tuple[socket.socket, bytes]:
    """A raw GET of ``path`` on a new connection; the socket and the answer's first bytes."""
    host, port = base.removeprefix("http://").split(":")
    sock = socket.create_connection((host, int(port)), timeout=10.0)
    sock.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n".encode())
    head = sock.recv(65536)
    while b"\r\n\r\n" not in head:
        head += sock.recv(65536)
    if b" 200 " not in head.split(b"\r\n", 1)[0]:  # a problem: read its whole body
        top, _, body = head.partition(b"\r\n\r\n")
        length = next(
            int(line.split(b":", 1)[1])
            for line in top.lower().split(b"\r\n")
            if line.startswith(b"content-length:")
        )
        while len(body) < length:
            body += sock.recv(65536)
        head = top + b"\r\n\r\n" + body
    return sock, head


def test_max_streams_holds_for_the_host_with_two_uvicorn_workers(tmp_path: Path) -> None:
    folder = tmp_path / "prometheus"
    folder.mkdir()
    env = {
        "PROMETHEUS_MULTIPROC_DIR": str(folder),
        "WAYPATH_PLANNER_WORKERS": "1",
        "WAYPATH_MAX_STREAMS": "2",
    }
    with (
        running_server(tmp_path / "s.sqlite3", tmp_path / "s.log", "--workers", "2", **env) as base,
        httpx.Client(base_url=base, timeout=60) as client,
    ):
        long = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 600.0]}
        stored = client.post("/v1/trajectories", params={"store": "true"}, json=long)
        path = f"/v1/trajectories/{stored.json()['id']}/stream?rate=10"
        # six connections, spread over both workers by the kernel: per process the cap
        # would let up to four through; for the host, exactly two
        opened = [_open_stream(base, path) for _ in range(6)]
        try:
            statuses = [head.split(b"\r\n", 1)[0] for _, head in opened]
            assert sum(b" 200 " in status for status in statuses) == 2, statuses
            assert sum(b" 503 " in status for status in statuses) == 4, statuses
            refused = [head for _, head in opened if b" 503 " in head.split(b"\r\n", 1)[0]]
            assert all(b"on this host" in head for head in refused), refused
        finally:
            for sock, _ in opened:
                sock.close()
        deadline = time.monotonic() + 15.0  # closed streams give their slots back
        while True:
            sock, head = _open_stream(base, path)
            sock.close()
            if b" 200 " in head.split(b"\r\n", 1)[0]:
                break
            assert time.monotonic() < deadline, "the closed streams kept their slots"
            time.sleep(0.2)


def test_two_waypoint_closed_forms_are_planned_without_the_hop(tmp_path: Path) -> None:
    log = tmp_path / "i.log"
    with (
        running_server(tmp_path / "i.sqlite3", log, WAYPATH_PLANNER_WORKERS="1") as base,
        httpx.Client(base_url=base, timeout=60) as client,
    ):
        three = {"method": "cubic", "waypoints": [[0.0], [1.0], [0.5]], "times": [0.0, 1.0, 2.0]}
        sampled = dict(CUBIC, sample_rate=2000.0)  # 2002 samples x 3 numbers: over 3000
        for name, body in [("two", CUBIC), ("three", three), ("sampled", sampled)]:
            answer = client.post("/v1/trajectories", json=body, headers={"X-Request-ID": name})
            assert answer.status_code == 200, answer.text
            assert answer.json()["verification"]["ok"] is True
        stored = client.post(
            "/v1/trajectories",
            params={"store": "true"},
            json=CUBIC,
            headers={"X-Request-ID": "stored"},
        )
        assert stored.status_code == 200 and stored.json()["id"]
        again = client.get(f"/v1/trajectories/{stored.json()['id']}")
        assert again.json()["verification"]["ok"] is True
    lines = {line.get("request_id"): line for line in _lines(log) if line["event"] == "request"}
    assert lines["two"]["planner_inline"] is True and lines["two"]["planner_status"] == "ok"
    assert lines["stored"]["planner_inline"] is True
    assert "planner_inline" not in lines["three"] and lines["three"]["planner_status"] == "ok"
    assert "planner_inline" not in lines["sampled"]
