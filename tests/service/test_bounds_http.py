"""Bounded work through HTTP (issue 12 §5): cost caps, budgets, streams, slow clients, logs.

One server on loopback with a 2 s ``solve_timeout`` (as the issue measured), a
1 s header and body timeout, at most two streams, and the test-only fault
planners. Every wait is bounded by a client timeout; nothing asserts a time.
"""

from __future__ import annotations

import concurrent.futures
import json
import signal
import socket
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from schemas.examples.cartesian import CARTESIAN_EXAMPLES
from tests._server import running_server, server_process
from tests.service.test_kill_http import _descendants

pytestmark = pytest.mark.http

SOLVE_TIMEOUT = 2.0
WORK_PER_SECOND = 50_000.0  # the default of max_work_per_second


@dataclass
class Server:
    """The module's server: its URL, a client and its log file."""

    base: str
    client: httpx.Client
    log: Path

    def log_lines(self, needle: str) -> list[dict[str, Any]]:
        """The JSON log lines that mention ``needle``."""
        lines = [line for line in self.log.read_text().splitlines() if needle in line]
        return [json.loads(line) for line in lines]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    folder: Path = tmp_path_factory.mktemp("bounds")
    log = folder / "uvicorn.log"
    with (
        running_server(
            folder / "b.sqlite3",
            log,
            WAYPATH_TEST_FAULTS="true",
            WAYPATH_PLANNER_WORKERS="2",
            WAYPATH_SOLVE_TIMEOUT=str(SOLVE_TIMEOUT),
            WAYPATH_DEADLINE_GRACE="1.0",  # the planners must stop themselves first
            WAYPATH_HEADER_TIMEOUT="1",
            WAYPATH_BODY_TIMEOUT="1",
            WAYPATH_MAX_STREAMS="2",
        ) as base,
        httpx.Client(base_url=base, timeout=30.0) as client,
    ):
        yield Server(base, client, log)


def _snap_request(waypoints: int, joints: int = 16) -> dict[str, Any]:
    rng = np.random.default_rng(waypoints)
    return {
        "method": "min_jerk",
        "objective": "snap",
        "waypoints": np.cumsum(rng.uniform(-1.0, 1.0, (waypoints, joints)), axis=0).tolist(),
        "limits": {
            "velocity": [1.0] * joints,
            "acceleration": [2.0] * joints,
            "jerk": [10.0] * joints,
        },
    }


def _small_cubic_is_served(server: Server) -> None:
    cubic = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}
    assert server.client.post("/v1/trajectories", json=cubic).status_code == 200


# -- cost estimate and budgets ---------------------------------------------------


def test_min_jerk_snap_300_by_16_is_refused_before_solving(server: Server) -> None:
    answer = server.client.post("/v1/trajectories", json=_snap_request(300), timeout=10.0)
    assert answer.status_code == 413
    body = answer.json()
    assert body["type"] == "/problems/too-large"
    assert "max_work_per_second" in body["detail"]
    assert body["limit"] == WORK_PER_SECOND * SOLVE_TIMEOUT
    # joints x ((N - 1) (degree + 1))^2, degree 7 for snap
    assert body["estimate"] == 16 * (299 * 8) ** 2
    assert body["errors"][0]["loc"] == ["body", "waypoints"]
    _small_cubic_is_served(server)


def test_min_jerk_snap_10_by_16_solves_or_stops_on_its_budget(server: Server) -> None:
    answer = server.client.post("/v1/trajectories", json=_snap_request(10))
    assert answer.status_code in (200, 422), answer.text
    body = answer.json()
    if answer.status_code == 200:
        assert body["verification"]["ok"] is True
    else:
        assert body["type"] == "/problems/solver-timeout"
        # the planner's own stop (the pool's kill says "ran past its deadline")
        assert "exceeded the time budget of 2 s" in body["detail"], body["detail"]
    _small_cubic_is_served(server)


def test_a_min_jerk_replay_of_a_long_program_is_refused_before_solving(server: Server) -> None:
    limits = {"velocity": [1.0] * 16, "acceleration": [2.0] * 16, "jerk": [10.0] * 16}
    program = server.client.post(
        "/v1/programs", json={"name": "long", "dof": 16, "speed": 1.0, "limits": limits}
    ).json()
    for k in range(15):
        point = {"positions": [0.1 * k] * 16}
        assert server.client.post(f"/v1/programs/{program['id']}/points", json=point).is_success
    answer = server.client.post(
        f"/v1/programs/{program['id']}/replay", json={"method": "min_jerk"}, timeout=10.0
    )
    assert answer.status_code == 413, answer.text
    body = answer.json()
    assert body["estimate"] == 16 * (14 * 6) ** 2  # objective jerk: degree 5
    assert body["limit"] == WORK_PER_SECOND * SOLVE_TIMEOUT


def test_a_replay_gets_the_budget_and_stops_itself(server: Server) -> None:
    # 10 points x 16 joints, min_jerk (objective jerk) with limits: 16 x (9 x 6)^2 = 46,656
    # units, under the cap of 100,000, and far more than 2 s of work: the replay's planner
    # must stop on the request's budget itself (the pool's kill would say "ran past")
    limits = {"velocity": [1.0] * 16, "acceleration": [2.0] * 16, "jerk": [10.0] * 16}
    program = server.client.post(
        "/v1/programs", json={"name": "budget", "dof": 16, "speed": 1.0, "limits": limits}
    ).json()
    rng = np.random.default_rng(7)
    for row in np.cumsum(rng.uniform(-1.0, 1.0, (10, 16)), axis=0).tolist():
        point = server.client.post(f"/v1/programs/{program['id']}/points", json={"positions": row})
        assert point.is_success, point.text
    answer = server.client.post(
        f"/v1/programs/{program['id']}/replay", json={"method": "min_jerk"}, timeout=20.0
    )
    assert answer.status_code in (200, 422), answer.text
    body = answer.json()
    if answer.status_code == 200:  # a machine fast enough to finish in the budget
        assert body["verification"]["ok"] is True
    else:
        assert body["type"] == "/problems/solver-timeout"
        assert "exceeded the time budget of 2 s" in body["detail"], body["detail"]
        assert "replay fewer points" in body["detail"], body["detail"]
    _small_cubic_is_served(server)


def test_a_cartesian_line_at_1e_7_stops_on_its_budget(server: Server) -> None:
    # the issue's 13.7 s request: the line either stops on its budget itself, or (the
    # refinement being faster now) reaches its cap of via points first and is refused
    request = dict(CARTESIAN_EXAMPLES["ur5e_line"]["value"], tolerance=1e-7)
    answer = server.client.post("/v1/trajectories/cartesian", json=request)
    assert answer.status_code in (413, 422), answer.text
    body = answer.json()
    if answer.status_code == 422:
        assert body["type"] == "/problems/solver-timeout"
        assert "exceeded the time budget of 2 s" in body["detail"], body["detail"]
        assert body["errors"][0]["loc"] == ["body", "time_budget"]
    else:
        assert body["type"] == "/problems/too-large"
        assert "max_points" in body["detail"], body["detail"]
        assert body["errors"][0]["loc"] == ["body", "tolerance"]
    _small_cubic_is_served(server)


def test_parsing_a_2000_by_2000_grid_counts_against_the_budget(server: Server) -> None:
    request = {
        "method": "grid",
        "occupancy": {"rows": ["." * 2000] * 2000, "resolution": 1.0, "origin": [0.0, 0.0]},
        "robot": {"shape": "point"},
        "start": [0.5, 0.5],
        "goal": [1999.5, 1999.5],
        # the estimate, 4 million cells / 8000 = 500 units, fits under the cap of 50,000 x
        # 0.011 s = 550; parsing and building the world alone take some 35 ms on one core
        "time_budget": 0.011,
    }
    answer = server.client.post("/v1/paths", json=request)
    assert answer.status_code == 422, answer.text
    body = answer.json()
    assert body["type"] == "/problems/solver-timeout"
    assert "parsing the occupancy grid" in body["detail"], body["detail"]
    # with a budget of 1 ms the same grid is refused before it is parsed
    answer = server.client.post("/v1/paths", json=dict(request, time_budget=0.001))
    assert answer.status_code == 413, answer.text
    assert answer.json()["estimate"] == 500.0


# -- streams -----------------------------------------------------------------------


def _stored_long_trajectory(server: Server, seconds: float) -> str:
    cubic = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, seconds]}
    answer = server.client.post("/v1/trajectories", params={"store": "true"}, json=cubic)
    assert answer.status_code == 200
    return str(answer.json()["id"])


def _raw_get(server: Server, path: str, request_id: str) -> socket.socket:
    host, port = server.base.removeprefix("http://").split(":")
    sock = socket.create_connection((host, int(port)), timeout=10.0)
    sock.sendall(
        f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Request-ID: {request_id}\r\n\r\n".encode()
    )
    return sock


def _wait_for_log(server: Server, needle: str, event: str) -> list[dict[str, Any]]:
    deadline = time.monotonic() + 15.0
    while time.monotonic() < deadline:
        lines = [line for line in server.log_lines(needle) if line.get("event") == event]
        if lines:
            return lines
        time.sleep(0.2)
    raise AssertionError(f"no {event!r} log line for {needle!r} within 15 s")


def test_an_unpaced_stream_of_198k_setpoints_does_not_block_livez(server: Server) -> None:
    trajectory_id = _stored_long_trajectory(server, 198.0)
    url = f"{server.base}/v1/trajectories/{trajectory_id}/stream"

    def read_all() -> int:
        events = 0
        with httpx.stream("GET", url, params={"rate": 1000, "realtime": "false"}, timeout=120) as r:
            assert r.status_code == 200
            for line in r.iter_lines():
                events += line.startswith("id: ")
        return events

    with concurrent.futures.ThreadPoolExecutor(1) as executor:
        reading = executor.submit(read_all)
        probes = 0
        while not reading.done():
            # each probe is bounded: a blocked event loop fails it
            assert httpx.get(f"{server.base}/livez", timeout=5.0).status_code == 200
            probes += 1
            time.sleep(0.05)
        assert reading.result() == 198_001
    assert probes >= 1


def test_an_abandoned_stream_stops_and_logs_one_line(server: Server) -> None:
    trajectory_id = _stored_long_trajectory(server, 198.0)
    request_id = "abandoned-stream"
    sock = _raw_get(
        server, f"/v1/trajectories/{trajectory_id}/stream?rate=1000&realtime=false", request_id
    )
    received = b""
    while len(received) < 64_000:
        received += sock.recv(65536)
    assert b" 200 " in received.split(b"\r\n", 1)[0]
    sock.close()
    ended = _wait_for_log(server, request_id, "stream-ended")
    assert len(ended) == 1
    assert ended[0]["completed"] is False and ended[0]["client_gone"] is True
    assert ended[0]["events"] < 198_001
    time.sleep(1.0)  # nothing more is logged for it afterwards
    lines = server.log_lines(request_id)
    assert [line["event"] for line in lines].count("stream-ended") == 1
    assert len(server.log_lines("socket.send() raised exception")) <= 1


def test_streams_beyond_max_streams_get_a_503_with_retry_after(server: Server) -> None:
    trajectory_id = _stored_long_trajectory(server, 600.0)
    path = f"/v1/trajectories/{trajectory_id}/stream?rate=10"
    held = [_raw_get(server, path, f"held-{k}") for k in range(2)]
    try:
        for sock in held:
            assert b" 200 " in sock.recv(4096).split(b"\r\n", 1)[0]
        answer = server.client.get(path)
        assert answer.status_code == 503
        assert answer.headers["retry-after"] == "1"
        body = answer.json()
        assert body["type"] == "/problems/overloaded"
        assert body["limit"] == 2 and "max_streams" in body["detail"]
    finally:
        for sock in held:
            sock.close()
    deadline = time.monotonic() + 15.0  # the closed streams free their places
    while True:
        with httpx.stream("GET", f"{server.base}{path}", timeout=10.0) as answer:
            if answer.status_code == 200:
                break
        assert time.monotonic() < deadline, "the closed streams kept their places"
        time.sleep(0.2)


# -- slow clients ------------------------------------------------------------------


def _connect(server: Server) -> socket.socket:
    host, port = server.base.removeprefix("http://").split(":")
    return socket.create_connection((host, int(port)), timeout=10.0)


def test_half_sent_request_heads_are_dropped(server: Server) -> None:
    sockets = [_connect(server) for _ in range(50)]
    try:
        for sock in sockets:
            sock.sendall(b"GET /livez HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Half")
        for sock in sockets:
            assert sock.recv(1024) == b""  # closed by the server (the 10 s timeout fails it)
    finally:
        for sock in sockets:
            sock.close()
    assert server.client.get("/livez").status_code == 200


def _read_answer(sock: socket.socket) -> bytes:
    """One whole answer with a ``Content-Length`` (head and body)."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(4096)
        assert chunk, f"connection closed after {data!r}"
        data += chunk
    head, body = data.split(b"\r\n\r\n", 1)
    length = next(
        int(line.split(b":", 1)[1])
        for line in head.split(b"\r\n")
        if line.lower().startswith(b"content-length:")
    )
    while len(body) < length:
        body += sock.recv(4096)
    return head + b"\r\n\r\n" + body


def test_a_head_sent_in_pieces_within_the_timeout_is_served(server: Server) -> None:
    with _connect(server) as sock:
        sock.sendall(b"GET /livez HTTP/1.1\r\n")
        time.sleep(0.3)
        sock.sendall(b"Host: 127.0.0.1\r\n\r\n")
        assert _read_answer(sock).startswith(b"HTTP/1.1 200 ")
        # kept alive: the next head has its own timeout, and is served too
        time.sleep(0.6)
        sock.sendall(b"GET /livez HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
        assert _read_answer(sock).startswith(b"HTTP/1.1 200 ")


def test_a_truncated_body_gets_a_408(server: Server) -> None:
    with _connect(server) as sock:
        sock.sendall(
            b"POST /v1/trajectories HTTP/1.1\r\nHost: 127.0.0.1\r\n"
            b'Content-Type: application/json\r\nContent-Length: 100\r\n\r\n{"method":'
        )
        answer = _read_answer(sock)
    assert answer.startswith(b"HTTP/1.1 408 "), answer[:200]
    assert b"application/problem+json" in answer and b"body_timeout" in answer


# -- idempotent program stores -----------------------------------------------------


def test_idempotency_key_on_program_creation(server: Server) -> None:
    created = [
        server.client.post(
            "/v1/programs", json={"name": "idem", "dof": 2}, headers={"Idempotency-Key": "p-1"}
        )
        for _ in range(2)
    ]
    assert [c.status_code for c in created] == [201, 201]
    assert created[0].json() == created[1].json()
    other = server.client.post(
        "/v1/programs", json={"name": "idem", "dof": 2}, headers={"Idempotency-Key": "p-2"}
    )
    assert other.json()["id"] != created[0].json()["id"]
    names = [p["id"] for p in server.client.get("/v1/programs").json()["programs"]]
    assert names.count(created[0].json()["id"]) == 1


def test_idempotency_key_on_taught_points(server: Server) -> None:
    program = server.client.post("/v1/programs", json={"name": "points", "dof": 2}).json()
    points = f"/v1/programs/{program['id']}/points"
    first = server.client.post(
        points, json={"positions": [0.0, 0.0]}, headers={"Idempotency-Key": "a"}
    )
    again = server.client.post(
        points, json={"positions": [0.0, 0.0]}, headers={"Idempotency-Key": "a"}
    )
    second = server.client.post(
        points, json={"positions": [1.0, 0.5]}, headers={"Idempotency-Key": "b"}
    )
    plain = server.client.post(points, json={"positions": [2.0, 1.0]})
    assert [r.status_code for r in (first, again, second, plain)] == [201] * 4
    assert first.json() == again.json()
    stored = server.client.get(f"/v1/programs/{program['id']}").json()["points"]
    assert [p["positions"] for p in stored] == [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]
    too_long = server.client.post(
        points, json={"positions": [0.0, 0.0]}, headers={"Idempotency-Key": "k" * 257}
    )
    assert too_long.status_code == 422
    assert too_long.json()["errors"][0]["loc"] == ["header", "idempotency-key"]


# -- logs --------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["raise", "segfault"])
def test_a_500_writes_one_structured_error_line(server: Server, kind: str) -> None:
    request_id = f"five-hundred-{kind}"
    answer = server.client.post(f"/v1/_faults/{kind}", headers={"X-Request-ID": request_id})
    assert answer.status_code == 500
    time.sleep(0.5)  # the log line is written before the answer; give the file a moment
    text = server.log.read_text()
    for line in text.splitlines():  # every line is one JSON object: no loose traceback
        json.loads(line)
    lines = server.log_lines(request_id)
    errors = [line for line in lines if line["level"] == "error"]
    assert len(errors) == 1, lines
    assert [line["event"] for line in lines].count("request") == 1


# -- shutdown ----------------------------------------------------------------------


def _gone(pid: int) -> bool:
    """The process exited (a zombie counts: it runs nothing)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True


def _command(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return "?"


def test_sigterm_with_a_slow_call_in_flight_exits_within_a_bounded_time(tmp_path: Path) -> None:
    with server_process(
        tmp_path / "s.sqlite3",
        tmp_path / "uvicorn.log",
        "--timeout-graceful-shutdown",
        "2",  # as `make serve` and the image set it (15 there)
        WAYPATH_TEST_FAULTS="true",
        WAYPATH_PLANNER_WORKERS="1",
        WAYPATH_SOLVE_TIMEOUT="120",
        WAYPATH_DRAIN_TIMEOUT="2",
    ) as (base, proc):
        workers = _descendants(proc.pid)
        with concurrent.futures.ThreadPoolExecutor(1) as executor:
            slow = executor.submit(
                httpx.post, f"{base}/v1/_faults/sleep", params={"seconds": 100}, timeout=60.0
            )
            time.sleep(1.0)  # the call is running in the worker
            assert not slow.done()
            proc.send_signal(signal.SIGTERM)
            proc.wait(timeout=30)  # bounded: uvicorn's grace, then the pool's drain and kill
            with pytest.raises(httpx.HTTPError):  # the slow call was cut, not answered late
                slow.result(timeout=30).raise_for_status()
        assert proc.returncode is not None
        deadline = time.monotonic() + 10.0  # no planner process outlives the service
        while (alive := [pid for pid in workers if not _gone(pid)]) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not alive, [_command(pid) for pid in alive]
