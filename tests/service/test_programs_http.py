"""Teach and replay: ``/v1/programs`` over real HTTP."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

pytestmark = pytest.mark.http


def _program(http: httpx.Client, **fields: Any) -> dict[str, Any]:
    r = http.post("/v1/programs", json={"name": "pick", "dof": 2, **fields})
    assert r.status_code == 201, r.text
    return r.json()


def _teach(http: httpx.Client, program_id: str, *points: dict[str, Any]) -> None:
    for point in points:
        r = http.post(f"/v1/programs/{program_id}/points", json=point)
        assert r.status_code == 201, r.text


def test_create_get_list_delete(http: httpx.Client) -> None:
    program = _program(http, speed=0.5, limits={"velocity": [2.0, 2.0]})
    assert program["points"] == []
    assert program["limits"] == {"velocity": [2.0, 2.0], "acceleration": None, "jerk": None}
    r = http.post(f"/v1/programs/{program['id']}/points", json={"positions": [0.1, 0.2]})
    assert r.json() == {"index": 0, "positions": [0.1, 0.2], "speed": None, "dwell": None}
    r = http.post(
        f"/v1/programs/{program['id']}/points", json={"positions": [0.3, 0.4], "speed": 1.5}
    )
    assert r.json() == {"index": 1, "positions": [0.3, 0.4], "speed": 1.5, "dwell": None}
    got = http.get(f"/v1/programs/{program['id']}").json()
    assert [p["positions"] for p in got["points"]] == [[0.1, 0.2], [0.3, 0.4]]
    listing = http.get("/v1/programs", params={"limit": 500}).json()
    assert program["id"] in [p["id"] for p in listing["programs"]]
    assert listing["total"] >= 1
    assert http.delete(f"/v1/programs/{program['id']}").status_code == 204
    gone = http.get(f"/v1/programs/{program['id']}")
    assert gone.status_code == 404
    assert gone.json()["type"] == "/problems/not-found"
    assert program["id"] in gone.json()["detail"]
    assert gone.json()["errors"][0]["loc"] == ["path", "program_id"]
    assert http.delete(f"/v1/programs/{program['id']}").status_code == 404
    assert (
        http.post(f"/v1/programs/{program['id']}/points", json={"positions": [0, 0]}).status_code
        == 404
    )


def test_list_pages(http: httpx.Client) -> None:
    ids = [_program(http, name=f"page-{k}")["id"] for k in range(3)]
    everything = http.get("/v1/programs", params={"limit": 500}).json()
    order = [p["id"] for p in everything["programs"]]
    start = order.index(ids[0])
    page = http.get("/v1/programs", params={"limit": 2, "offset": start + 1}).json()
    assert [p["id"] for p in page["programs"]] == ids[1:3]
    assert http.get("/v1/programs", params={"limit": 0}).status_code == 422


def test_replay_uses_the_taught_speeds(http: httpx.Client) -> None:
    program = _program(http, speed=0.5)
    _teach(
        http,
        program["id"],
        {"positions": [0.0, 0.0]},
        {"positions": [1.0, 0.5]},  # 1 rad at 0.5 rad/s: 2 s
        {"positions": [1.0, -0.5], "speed": 2.0},  # 1 rad at 2 rad/s: 0.5 s
    )
    r = http.post(f"/v1/programs/{program['id']}/replay", json={"method": "cubic"})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["method"] == "cubic"
    assert answer["breakpoints"] == pytest.approx([0.0, 2.0, 2.5])
    assert answer["verification"]["ok"] is True
    assert any("replay of program" in note for note in answer["diagnostics"]["notes"])
    # The same request sent to POST /v1/trajectories gives the same motion.
    direct = http.post(
        "/v1/trajectories",
        json={
            "method": "cubic",
            "waypoints": [[0.0, 0.0], [1.0, 0.5], [1.0, -0.5]],
            "times": [0.0, 2.0, 2.5],
        },
    ).json()
    assert answer["coefficients"] == direct["coefficients"]


def test_replay_without_a_body_is_cubic_and_can_be_stored(http: httpx.Client) -> None:
    program = _program(http, speed=1.0)
    _teach(http, program["id"], {"positions": [0.0, 0.0]}, {"positions": [0.5, 1.0]})
    r = http.post(f"/v1/programs/{program['id']}/replay", params={"store": "true"})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["method"] == "cubic"
    assert answer["duration"] == pytest.approx(1.0)
    assert http.get(f"/v1/trajectories/{answer['id']}").json() == answer


def test_replay_override_speed_quintic_and_samples(http: httpx.Client) -> None:
    program = _program(http)
    _teach(http, program["id"], {"positions": [0.0, 0.0]}, {"positions": [0.5, -1.0]})
    r = http.post(
        f"/v1/programs/{program['id']}/replay",
        json={"method": "quintic", "speed": 0.25, "start_time": 1.0, "sample_rate": 2},
    )
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["breakpoints"] == pytest.approx([1.0, 5.0])
    assert answer["samples"]["position"][0] == [0.0, 0.0]
    assert answer["samples"]["position"][-1] == pytest.approx([0.5, -1.0], abs=1e-12)


def test_replay_too_fast_for_the_limits_is_infeasible(http: httpx.Client) -> None:
    program = _program(http, speed=1.0, limits={"velocity": [1.0, 1.0]})
    _teach(http, program["id"], {"positions": [0.0, 0.0]}, {"positions": [1.0, 0.0]})
    # A rest-to-rest cubic peaks at 1.5 times its average speed.
    r = http.post(f"/v1/programs/{program['id']}/replay", json={})
    assert r.status_code == 422
    problem = r.json()
    assert problem["type"] == "/problems/infeasible"
    assert problem["minimum_duration"] == pytest.approx(1.5)
    slower = http.post(f"/v1/programs/{program['id']}/replay", json={"speed": 0.6})
    assert slower.status_code == 200


def test_replay_needs_two_points_and_a_speed(http: httpx.Client) -> None:
    program = _program(http)
    _teach(http, program["id"], {"positions": [0.0, 0.0]})
    r = http.post(f"/v1/programs/{program['id']}/replay", json={})
    assert r.status_code == 422
    assert "at least 2" in r.json()["detail"]
    _teach(http, program["id"], {"positions": [1.0, 0.0]})
    r = http.post(f"/v1/programs/{program['id']}/replay", json={})
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["body", "speed"]
    assert "no speed" in r.json()["detail"]


def test_replay_of_a_repeated_point_is_a_dwell(http: httpx.Client) -> None:
    program = _program(http, speed=1.0)
    _teach(http, program["id"], {"positions": [0.5, 0.5]}, {"positions": [0.5, 0.5]})
    r = http.post(f"/v1/programs/{program['id']}/replay", json={"dwell": 2.5})
    assert r.status_code == 200, r.text
    assert r.json()["breakpoints"] == [0.0, 2.5] and r.json()["verification"]["ok"]
    # a move too short for its speed (not a repetition) is still refused
    _teach(http, program["id"], {"positions": [0.5, 0.5 + 1e-9]})
    r = http.post(f"/v1/programs/{program['id']}/replay", json={})
    assert r.status_code == 422
    assert "point 0 to point 1" in r.json()["detail"]


def test_replay_with_a_method_not_available_names_the_choices(http: httpx.Client) -> None:
    program = _program(http, speed=1.0)
    _teach(http, program["id"], {"positions": [0.0, 0.0]}, {"positions": [1.0, 1.0]})
    r = http.post(f"/v1/programs/{program['id']}/replay", json={"method": "no_such"})
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"][:2] == ["body", "method"]


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"name": "x", "dof": 0}, ["body", "dof"]),
        ({"name": "x", "dof": 17}, ["body", "dof"]),
        ({"name": "", "dof": 2}, ["body", "name"]),
        ({"name": "x", "dof": 2, "speed": 0}, ["body", "speed"]),
        ({"name": "x", "dof": 2, "speed": "fast"}, ["body", "speed"]),
        ({"name": "x", "dof": 2, "colour": "red"}, ["body", "colour"]),
        ({"name": "x", "dof": 2, "limits": {"velocity": [1.0]}}, ["body", "limits", "velocity"]),
    ],
)
def test_bad_programs_are_validation_problems(
    http: httpx.Client, body: dict[str, Any], loc: list[str]
) -> None:
    r = http.post("/v1/programs", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["type"] == "/problems/validation"
    assert r.json()["errors"][0]["loc"] == loc


def test_a_point_must_have_one_position_per_joint(http: httpx.Client) -> None:
    program = _program(http)
    r = http.post(f"/v1/programs/{program['id']}/points", json={"positions": [0.0, 1.0, 2.0]})
    assert r.status_code == 422
    assert "dof = 2" in r.json()["detail"]
    r = http.post(
        f"/v1/programs/{program['id']}/points",
        content=b'{"positions": [0.0, NaN]}',
        headers={"content-type": "application/json"},
    )
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"][:2] == ["body", "positions"]


def test_a_program_holds_at_most_the_waypoint_cap(http: httpx.Client) -> None:
    program = _program(http, dof=1, speed=1.0)
    for k in range(1000):
        r = http.post(f"/v1/programs/{program['id']}/points", json={"positions": [k * 0.01]})
        assert r.status_code == 201
    r = http.post(f"/v1/programs/{program['id']}/points", json={"positions": [0.0]})
    assert r.status_code == 413
    problem = r.json()
    assert problem["type"] == "/problems/too-large"
    assert problem["limit"] == 1000
    assert "1000 points" in problem["detail"]
    assert len(http.get(f"/v1/programs/{program['id']}").json()["points"]) == 1000
