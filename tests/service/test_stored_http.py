"""Stored trajectories, setpoint tables and SSE streams over real HTTP."""

from __future__ import annotations

import csv
import io
import json
import math
import time
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests._metrics import metric
from tests._server import running_server

pytestmark = pytest.mark.http

TWO_JOINTS = {
    "method": "quintic",
    "waypoints": [[0.0, 1.0], [1.0, -1.0], [0.5, 0.0]],
    "times": [0.0, 1.5, 3.0],
    "sample_rate": 10,
}


def _store(http: httpx.Client, body: dict[str, Any]) -> dict[str, Any]:
    r = http.post("/v1/trajectories", params={"store": "true"}, json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert isinstance(answer["id"], str) and answer["id"]
    return answer


def _events(text: str) -> list[dict[str, str]]:
    """Parse an SSE body into its events (comments dropped)."""
    events = []
    for block in text.split("\n\n"):
        fields: dict[str, str] = {}
        for line in block.splitlines():
            if not line or line.startswith(":"):
                continue
            name, _, value = line.partition(": ")
            fields[name] = value
        if fields:
            events.append(fields)
    return events


def test_store_returns_an_id_and_get_returns_the_same_answer(http: httpx.Client) -> None:
    answer = _store(http, TWO_JOINTS)
    again = http.get(f"/v1/trajectories/{answer['id']}")
    assert again.status_code == 200
    assert again.headers["content-type"].startswith("application/json")
    assert again.json() == answer


def test_without_store_there_is_no_id(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json=TWO_JOINTS)
    assert r.status_code == 200
    assert r.json()["id"] is None


def test_store_flag_must_be_a_boolean(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", params={"store": "maybe"}, json=TWO_JOINTS)
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["query", "store"]


@pytest.mark.parametrize("suffix", ["", "/table?rate=10", "/stream?rate=10"])
def test_unknown_id_is_a_not_found_problem_naming_it(http: httpx.Client, suffix: str) -> None:
    r = http.get(f"/v1/trajectories/no-such-id{suffix}")
    assert r.status_code == 404
    assert r.headers["content-type"].startswith("application/problem+json")
    problem = r.json()
    assert problem["type"] == "/problems/not-found"
    assert "'no-such-id'" in problem["detail"]
    assert problem["id"] == "no-such-id"
    assert problem["errors"][0]["loc"] == ["path", "trajectory_id"]


def test_stored_answers_survive_a_restart(tmp_path: Path) -> None:
    db = tmp_path / "restart.sqlite3"
    log = tmp_path / "uvicorn.log"
    with running_server(db, log) as base, httpx.Client(base_url=base, timeout=60) as client:
        answer = _store(client, TWO_JOINTS)
        program = client.post("/v1/programs", json={"name": "kept", "dof": 1}).json()
        point = {"positions": [0.25], "speed": 0.5}
        assert client.post(f"/v1/programs/{program['id']}/points", json=point).status_code == 201
    with running_server(db, log) as base, httpx.Client(base_url=base, timeout=60) as client:
        again = client.get(f"/v1/trajectories/{answer['id']}")
        assert again.status_code == 200
        assert again.json() == answer
        kept = client.get(f"/v1/programs/{program['id']}").json()
        assert kept["name"] == "kept"
        assert kept["points"] == [{"index": 0, "positions": [0.25], "speed": 0.5, "dwell": None}]
        table = client.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 10})
        assert table.json()["position"] == answer["samples"]["position"]


def test_table_equals_the_answers_samples_at_the_same_rate(http: httpx.Client) -> None:
    answer = _store(http, TWO_JOINTS)
    r = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 10})
    assert r.status_code == 200
    table = r.json()
    assert table["id"] == answer["id"]
    assert table["dof"] == 2
    assert table["rate"] == 10
    for key in ("t", "position", "velocity", "acceleration"):
        assert table[key] == answer["samples"][key]


def test_table_times_follow_the_contract(http: httpx.Client) -> None:
    answer = _store(http, {**TWO_JOINTS, "times": [0.5, 1.2, 2.0], "sample_rate": 0})
    table = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 3}).json()
    # t_0 + k / 3 while before t_M = 2.0, then t_M itself.
    expected = [0.5 + k / 3 for k in range(5)] + [2.0]
    assert table["t"] == pytest.approx(expected, abs=1e-12)
    assert table["t"][-1] == 2.0
    assert table["position"][0] == [0.0, 1.0]
    assert table["position"][-1] == pytest.approx([0.5, 0.0], abs=1e-9)
    assert table["velocity"][-1] == pytest.approx([0.0, 0.0], abs=1e-9)


def test_csv_table_has_a_header_and_the_json_values(http: httpx.Client) -> None:
    answer = _store(http, TWO_JOINTS)
    base = f"/v1/trajectories/{answer['id']}/table"
    r = http.get(base, params={"rate": 10, "format": "csv"})
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/csv")
    rows = list(csv.reader(io.StringIO(r.text)))
    assert rows[0] == ["t", "q0", "q1", "qd0", "qd1", "qdd0", "qdd1"]
    table = http.get(base, params={"rate": 10}).json()
    assert len(rows) - 1 == len(table["t"])
    for k, row in enumerate(rows[1:]):
        values = [float(v) for v in row]
        assert values[0] == table["t"][k]
        assert values[1:3] == table["position"][k]
        assert values[3:5] == table["velocity"][k]
        assert values[5:7] == table["acceleration"][k]


@pytest.mark.parametrize("endpoint", ["table", "stream"])
@pytest.mark.parametrize("rate", ["0", "-1", "nan", "inf", "1e9", "fast", ""])
def test_bad_rate_is_a_validation_problem_naming_rate(
    http: httpx.Client, endpoint: str, rate: str
) -> None:
    answer = _store(http, TWO_JOINTS)
    r = http.get(f"/v1/trajectories/{answer['id']}/{endpoint}", params={"rate": rate})
    assert r.status_code == 422, r.text
    problem = r.json()
    assert problem["type"] == "/problems/validation"
    assert problem["errors"][0]["loc"] == ["query", "rate"]


def test_missing_rate_is_a_validation_problem(http: httpx.Client) -> None:
    answer = _store(http, TWO_JOINTS)
    r = http.get(f"/v1/trajectories/{answer['id']}/table")
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["query", "rate"]


@pytest.mark.parametrize("endpoint", ["table", "stream"])
def test_too_many_setpoints_is_too_large_naming_the_cap(http: httpx.Client, endpoint: str) -> None:
    answer = _store(http, TWO_JOINTS)
    # 3 s at 1e5 Hz is 300 002 setpoints; the default cap is 200 000.
    r = http.get(f"/v1/trajectories/{answer['id']}/{endpoint}", params={"rate": 1e5})
    assert r.status_code == 413
    problem = r.json()
    assert problem["type"] == "/problems/too-large"
    assert "200000" in problem["detail"] and "rate" in problem["detail"]
    assert problem["limit"] == 200000
    assert problem["errors"][0]["loc"] == ["query", "rate"]


def test_unknown_format_is_a_validation_problem(http: httpx.Client) -> None:
    answer = _store(http, TWO_JOINTS)
    r = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 1, "format": "xml"})
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["query", "format"]


def _stream(http: httpx.Client, trajectory_id: str, **params: object) -> list[dict[str, str]]:
    with http.stream("GET", f"/v1/trajectories/{trajectory_id}/stream", params=params) as r:
        assert r.status_code == 200
        assert r.headers["content-type"].startswith("text/event-stream")
        text = "".join(r.iter_text())
    return _events(text)


def test_unpaced_stream_sends_every_setpoint_then_end(http: httpx.Client) -> None:
    answer = _store(http, {**TWO_JOINTS, "sample_rate": 200})
    events = _stream(http, answer["id"], rate=200, realtime="false")
    samples = answer["samples"]
    assert len(events) == len(samples["t"]) + 1
    *setpoints, end = events
    assert end["event"] == "end"
    assert json.loads(end["data"]) == {"setpoints": len(samples["t"])}
    for k, event in enumerate(setpoints):
        assert "event" not in event
        assert event["id"] == str(k)
        data = json.loads(event["data"])
        assert data["t"] == samples["t"][k]
        assert data["position"] == samples["position"][k]
        assert data["velocity"] == samples["velocity"][k]
        assert data["acceleration"] == samples["acceleration"][k]


def test_paced_stream_sends_the_same_events(http: httpx.Client) -> None:
    body = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 0.4], "sample_rate": 20}
    answer = _store(http, body)
    events = _stream(http, answer["id"], rate=20)
    assert [e.get("event") for e in events] == [None] * 9 + ["end"]
    assert [json.loads(e["data"])["t"] for e in events[:-1]] == answer["samples"]["t"]
    positions = [json.loads(e["data"])["position"] for e in events[:-1]]
    assert positions == answer["samples"]["position"]
    assert all(math.isfinite(p[0]) for p in positions)


def test_server_keeps_answering_after_a_client_leaves_a_stream(http: httpx.Client) -> None:
    body = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 60.0]}
    answer = _store(http, body)
    with http.stream("GET", f"/v1/trajectories/{answer['id']}/stream", params={"rate": 1}) as r:
        chunks = r.iter_text()  # keep it: a dropped iterator closes the stream
        assert next(chunks).startswith("id: 0\n")
        assert metric(http, "waypath_streams_active") == 1
    # The connection is closed now; the server notices and stops the generator.
    deadline = time.monotonic() + 30
    while metric(http, "waypath_streams_active") != 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert metric(http, "waypath_streams_active") == 0
    assert http.get("/livez").status_code == 200
