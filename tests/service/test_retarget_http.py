"""Retargeting over real HTTP: store -> stream -> retarget -> the stream follows.

The oracles: the old answer's own coefficients (kept unchanged up to ``at``),
the new answer's setpoint table (what the followed stream must send), the
setpoint indices (consecutive across the retarget and a reconnect), and the
certificate (continuity at ``at`` and the limits, recomputed by the service).
"""

from __future__ import annotations

import json
from typing import Any

import httpx
import numpy as np
import pytest

from schemas.examples.retarget import (
    RETARGET_EXAMPLES,
    RETARGET_ME,
    TRACK_ME,
    TRACK_OBSERVATION_EXAMPLES,
)
from tests.service.test_stored_http import _events, _store

pytestmark = pytest.mark.http

RATE = 20


def _retarget(http: httpx.Client, trajectory_id: str, body: dict[str, Any]) -> httpx.Response:
    return http.post(f"/v1/trajectories/{trajectory_id}/retarget", json=body)


def _table(http: httpx.Client, trajectory_id: str) -> dict[str, Any]:
    r = http.get(f"/v1/trajectories/{trajectory_id}/table", params={"rate": RATE})
    assert r.status_code == 200, r.text
    return r.json()


@pytest.mark.parametrize("name", sorted(RETARGET_EXAMPLES))
def test_every_example_retargets_a_stored_motion(http: httpx.Client, name: str) -> None:
    old = _store(http, RETARGET_ME)
    example = RETARGET_EXAMPLES[name]["value"]
    r = _retarget(http, old["id"], example)
    assert r.status_code == 200, r.text
    new = r.json()
    assert new["verification"]["ok"] is True
    assert new["id"] and new["id"] != old["id"]
    assert new["retargeted_from"] == {"id": old["id"], "at": example["at"]}
    at = example["at"]
    kept = int(np.searchsorted(old["breakpoints"], at, side="left"))
    assert new["breakpoints"][:kept] == old["breakpoints"][:kept]
    assert new["breakpoints"][kept] == at  # the piece containing `at` is cut exactly there
    assert new["coefficients"][:kept] == old["coefficients"][:kept]  # same coefficients
    boundary = [c for c in new["verification"]["checks"] if c["kind"] == "boundary"]
    at_checks = {(c["quantity"], c["joint"]) for c in boundary if c["t"] == at}
    assert at_checks == {(q, j) for q in ("position", "velocity", "acceleration") for j in (0, 1)}
    assert any(
        c["kind"] == "limit" and c["quantity"] == "jerk" for c in new["verification"]["checks"]
    )
    end = new["breakpoints"][-1]
    target = example["target"]
    for quantity in ("position", "velocity", "acceleration"):
        expected = target.get(quantity, [0.0, 0.0])
        got = [c["actual"] for c in boundary if c["t"] == end and c["quantity"] == quantity]
        assert got == pytest.approx(expected, abs=1e-9)
    stored = http.get(f"/v1/trajectories/{old['id']}").json()
    assert stored["retargeted_to"] == {"id": new["id"], "at": at}


def test_a_running_stream_follows_the_retarget(http: httpx.Client, live_server: str) -> None:
    old = _store(http, RETARGET_ME)
    received = ""
    with (
        httpx.Client(base_url=live_server, timeout=30.0) as streamer,
        streamer.stream("GET", f"/v1/trajectories/{old['id']}/stream", params={"rate": RATE}) as r,
    ):
        assert r.status_code == 200
        chunks = r.iter_text()
        while received.count("id: ") < 5:  # a few paced setpoints: about 0.25 s in
            received += next(chunks)
        answer = _retarget(http, old["id"], RETARGET_EXAMPLES["new_goal_at_rest"]["value"])
        assert answer.status_code == 200, answer.text
        for chunk in chunks:
            received += chunk
    new = answer.json()
    events = _events(received)
    switches = [e for e in events if e.get("event") == "retarget"]
    assert len(switches) == 1
    switch = json.loads(switches[0]["data"])
    assert switch["id"] == new["id"] and switch["at"] == 1.0
    setpoints = [e for e in events if "id" in e]
    indices = [int(e["id"]) for e in setpoints]
    assert indices == list(range(len(indices)))  # no gap, no repeat across the retarget
    table = _table(http, new["id"])
    assert len(indices) == len(table["t"])  # it ends where the new motion ends
    for event in setpoints[switch["from_index"] :]:
        k, data = int(event["id"]), json.loads(event["data"])
        assert data["t"] == table["t"][k]
        assert data["position"] == pytest.approx(table["position"][k], abs=1e-12)
    assert events[-1]["event"] == "end"


def test_reconnecting_with_last_event_id_resumes_on_the_new_motion(http: httpx.Client) -> None:
    old = _store(http, RETARGET_ME)
    new = _retarget(http, old["id"], RETARGET_EXAMPLES["moving_goal"]["value"]).json()
    headers = {"Last-Event-ID": "10"}
    params = {"rate": RATE, "realtime": "false"}
    with http.stream(
        "GET", f"/v1/trajectories/{old['id']}/stream", params=params, headers=headers
    ) as r:
        assert r.status_code == 200
        events = _events("".join(r.iter_text()))
    assert events[0]["event"] == "retarget"
    assert json.loads(events[0]["data"])["id"] == new["id"]
    setpoints = [e for e in events if "id" in e]
    table = _table(http, new["id"])
    assert [int(e["id"]) for e in setpoints] == list(range(11, len(table["t"])))
    for event in setpoints:
        k, data = int(event["id"]), json.loads(event["data"])
        assert data["velocity"] == pytest.approx(table["velocity"][k], abs=1e-12)


def test_limits_come_from_the_stored_request_else_they_are_required(http: httpx.Client) -> None:
    unlimited = _store(
        http, {"method": "cubic", "waypoints": [[0.0, 0.0], [1.0, 1.0]], "times": [0.0, 3.0]}
    )
    r = _retarget(http, unlimited["id"], {"at": 1.0, "target": {"position": [1.0, 1.0]}})
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["body", "limits"]
    # a stored answer keeps its request's limits: the retarget defaults to them
    old = _store(http, RETARGET_ME)
    assert http.get(f"/v1/trajectories/{old['id']}").json()["limits"] == RETARGET_ME["limits"]
    without = dict(RETARGET_EXAMPLES["new_goal_at_rest"]["value"])
    del without["limits"]
    plain = _retarget(http, old["id"], without)
    assert plain.status_code == 200, plain.text
    assert plain.json()["limits"] == RETARGET_ME["limits"]
    old = _store(http, RETARGET_ME)
    first = _retarget(http, old["id"], RETARGET_EXAMPLES["new_goal_at_rest"]["value"]).json()
    second = _retarget(http, first["id"], {"at": 2.0, "target": {"position": [0.0, 0.0]}})
    assert second.status_code == 200, second.text
    assert second.json()["limits"] == RETARGET_ME["limits"]


def test_refusals_name_the_field(http: httpx.Client) -> None:
    old = _store(http, RETARGET_ME)
    limits = RETARGET_ME["limits"]
    late = _retarget(
        http, old["id"], {"at": 99.0, "target": {"position": [0, 0]}, "limits": limits}
    )
    assert late.status_code == 422 and late.json()["errors"][0]["loc"] == ["body", "at"]
    wrong = _retarget(http, old["id"], {"at": 1.0, "target": {"position": [0]}, "limits": limits})
    assert wrong.status_code == 422
    assert wrong.json()["errors"][0]["loc"] == ["body", "target", "position"]
    ok = _retarget(http, old["id"], {"at": 1.0, "target": {"position": [0, 0]}, "limits": limits})
    assert ok.status_code == 200
    again = _retarget(
        http, old["id"], {"at": 1.5, "target": {"position": [0, 0]}, "limits": limits}
    )
    assert again.status_code == 422
    assert again.json()["errors"][0]["loc"] == ["path", "trajectory_id"]
    missing = _retarget(http, "0" * 32, {"at": 1.0, "target": {"position": [0, 0]}})
    assert missing.status_code == 404


def test_a_track_observation_retargets_the_approach_to_meet_the_part(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories/track", params={"store": "true"}, json=TRACK_ME)
    assert r.status_code == 200, r.text
    old = r.json()
    example = TRACK_OBSERVATION_EXAMPLES["part_faster_and_shifted"]["value"]
    answer = http.post(f"/v1/trajectories/track/{old['id']}/observation", json=example)
    assert answer.status_code == 200, answer.text
    new = answer.json()
    assert new["verification"]["ok"] is True
    assert new["id"] != old["id"] and new["retargeted_from"] == {"id": old["id"], "at": 1.0}
    kept = int(np.searchsorted(old["breakpoints"], 1.0, side="left"))
    assert new["coefficients"][:kept] == old["coefficients"][:kept]
    meet = new["meeting_time"]
    assert meet > 1.0
    expected = np.array(example["position"]) + np.array(example["velocity"]) * (meet - 1.0)
    assert new["meeting"]["position"] == pytest.approx(expected.tolist(), abs=1e-12)
    assert new["meeting"]["velocity"] == example["velocity"]
    checks = new["verification"]["checks"]
    hand = [c for c in checks if c["quantity"] in ("hand_position", "hand_velocity")]
    assert {c["quantity"] for c in hand} == {"hand_position", "hand_velocity"}
    assert all(c["ok"] for c in hand)
    at_one = {c["quantity"] for c in checks if c["kind"] == "boundary" and c["t"] == 1.0}
    assert {"position", "velocity", "acceleration"} <= at_one  # continuity across t = 1 s
    refused = http.post(
        f"/v1/trajectories/track/{old['id']}/observation", json={**example, "t": 1.2}
    )
    assert refused.status_code == 422  # already retargeted: observe the newest answer
    plain = _store(http, RETARGET_ME)
    wrong = http.post(f"/v1/trajectories/track/{plain['id']}/observation", json=example)
    assert wrong.status_code == 422
