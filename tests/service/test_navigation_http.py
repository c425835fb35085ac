"""``/v1/navigation``: sessions, their storage and caps, and the simulated loop, over HTTP.

Oracle of every path length: ``POST /v1/paths`` ``grid`` on the map known at
that moment (unknown cells written as free), an independent A*.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from schemas.examples.navigation import MAZE_ROWS
from solvers.navigation.sensor import sense
from solvers.paths.world import occupancy_from_rows
from tests._server import running_server
from tests.solvers.paths.movingai import read_map, read_scenarios, require_data

pytestmark = pytest.mark.http

MAZE = MAZE_ROWS


def _grid_length(
    http: httpx.Client, rows: list[str], start: list[float], goal: list[float]
) -> float:
    """Length of ``/v1/paths`` grid on ``rows`` ('?' as free) between cell centres."""
    body = {
        "method": "grid",
        "occupancy": {"rows": [r.replace("?", ".") for r in rows]},
        "start": start,
        "goal": goal,
    }
    r = http.post("/v1/paths", json=body)
    assert r.status_code == 200, r.text
    return float(r.json()["length"])


def _open(http: httpx.Client, **extra: Any) -> dict[str, Any]:
    body = {
        "occupancy": {"rows": ["." * 10] * 10, "unknown": True},
        "start": [0.5, 0.5],
        "goal": [9.5, 9.5],
        "sensor": {"range": 3.0, "model": "rays"},
        **extra,
    }
    r = http.post("/v1/navigation", json=body)
    assert r.status_code == 201, r.text
    return dict(r.json())


@pytest.mark.parametrize(
    ("planner", "solver"), [("dstar_lite", "D* Lite"), ("mpgaa_star", "MPGAA*")]
)
def test_session_repairs_match_astar_and_can_be_deleted(
    http: httpx.Client, planner: str, solver: str
) -> None:
    first = _open(http, planner=planner)
    assert first["diagnostics"]["solver"] == f"waypath {solver} (numba)"
    assert first["length"] == pytest.approx(9 * math.sqrt(2), abs=1e-12)
    assert first["path"][0] == [0.5, 0.5] and first["path"][-1] == [9.5, 9.5]
    assert first["diagnostics"]["expansions"] > 0 and first["verification"]["ok"]
    sid = first["id"]
    # a wall across the diagonal, seen from (1, 1); the robot moves there
    wall = [[x + 0.5, 4.5] for x in range(0, 9)]
    r = http.post(
        f"/v1/navigation/{sid}/observations",
        json={"blocked": wall, "free": [[1.5, 1.5]], "position": [1.5, 1.5]},
    )
    assert r.status_code == 200, r.text
    repaired = r.json()
    assert repaired["path"][0] == [1.5, 1.5] and repaired["verification"]["ok"]
    assert repaired["diagnostics"]["solver"] == first["diagnostics"]["solver"]  # kept in storage
    assert all(p[1] != 4.5 or p[0] == 9.5 for p in repaired["path"])
    shown = http.get(f"/v1/navigation/{sid}").json()
    assert shown["known"][4] == "@" * 9 + "?" and shown["observations"] == 1
    assert shown["position"] == [1.5, 1.5] and shown["path"] == repaired["path"]
    assert repaired["length"] == pytest.approx(
        _grid_length(http, shown["known"], [1.5, 1.5], [9.5, 9.5]), abs=1e-12
    )
    # the last gap closes: no path on the known map, a 422 that keeps the session
    r = http.post(f"/v1/navigation/{sid}/observations", json={"blocked": [[9.5, 4.5]]})
    assert r.status_code == 422 and r.json()["type"] == "/problems/no-path"
    r = http.post(f"/v1/navigation/{sid}/observations", json={"free": [[9.5, 4.5]]})
    assert r.status_code == 200 and r.json()["length"] == pytest.approx(repaired["length"])
    assert http.delete(f"/v1/navigation/{sid}").status_code == 204
    assert http.get(f"/v1/navigation/{sid}").status_code == 404
    assert http.delete(f"/v1/navigation/{sid}").status_code == 404


def test_session_input_errors(http: httpx.Client) -> None:
    sid = _open(http)["id"]
    r = http.post(f"/v1/navigation/{sid}/observations", json={"blocked": [[12.0, 0.5]]})
    assert r.status_code == 422 and r.json()["errors"][0]["loc"][-2:] == ["blocked", 0]
    r = http.post(
        f"/v1/navigation/{sid}/observations", json={"position": [3.5, 3.5], "blocked": [[3.5, 3.5]]}
    )
    assert r.status_code == 422 and r.json()["type"] == "/problems/start-in-collision"
    r = http.post("/v1/navigation/nope/observations", json={})
    assert r.status_code == 404 and r.json()["type"] == "/problems/not-found"
    body = {"occupancy": {"rows": ["..@", "..."]}, "start": [2.5, 0.5], "goal": [0.5, 0.5],
            "sensor": {"range": 2.0}}  # fmt: skip
    r = http.post("/v1/navigation", json=body)
    assert r.status_code == 422 and r.json()["type"] == "/problems/start-in-collision"
    body["occupancy"] = {"rows": 3, "cols": 4, "unknown": True}
    body["start"] = [3.5, 2.5]
    r = http.post("/v1/navigation", json=body)
    assert r.status_code == 201 and r.json()["length"] == pytest.approx(3 + 2 * math.sqrt(2) - 2)


def test_sessions_survive_a_restart_and_are_capped(tmp_path: Path) -> None:
    db, log = tmp_path / "nav.sqlite3", tmp_path / "log.txt"
    caps = {"WAYPATH_NAVIGATION_MAX_SESSIONS": "2", "WAYPATH_NAVIGATION_MAX_CELLS": "400"}
    with running_server(db, log, **caps) as base, httpx.Client(base_url=base, timeout=120) as c:
        sid = _open(c)["id"]
        wall = {"blocked": [[x + 0.5, 4.5] for x in range(9)], "position": [0.5, 0.5]}
        before = c.post(f"/v1/navigation/{sid}/observations", json=wall).json()
        second = _open(c)["id"]
        tiny = {"occupancy": {"rows": ["."]}, "start": [0.5, 0.5], "goal": [0.5, 0.5],
                "sensor": {"range": 2.0}}  # fmt: skip
        r = c.post("/v1/navigation", json=tiny)
        assert r.status_code == 413 and r.json()["type"] == "/problems/too-large"
        assert c.delete(f"/v1/navigation/{second}").status_code == 204
        r = c.post("/v1/navigation", json={"occupancy": {"rows": 30, "cols": 30, "unknown": True},
                                           "start": [0.5, 0.5], "goal": [1.5, 0.5],
                                           "sensor": {"range": 2.0}})  # fmt: skip
        assert r.status_code == 413 and "cells" in r.json()["detail"]
    with running_server(db, log, **caps) as base, httpx.Client(base_url=base, timeout=120) as c:
        shown = c.get(f"/v1/navigation/{sid}").json()
        assert shown["path"] == before["path"] and shown["known"][4].startswith("@" * 9)
        r = c.post(f"/v1/navigation/{sid}/observations", json={"free": [[9.5, 4.5]]})
        assert r.status_code == 200 and r.json()["length"] == pytest.approx(before["length"])
    budget = {"WAYPATH_NAVIGATION_IDLE_TIMEOUT": "0.2", "WAYPATH_SOLVE_TIMEOUT": "0.05"}
    with running_server(db, log, **budget) as base:
        time.sleep(0.3)
        assert httpx.get(f"{base}/v1/navigation/{sid}", timeout=60).status_code == 404
        # the first plan keeps to solve_timeout: the start is walled in, so D* Lite (from the
        # goal) would expand every other cell of the 700 x 700 map before its no-path answer
        rows = ["." * 700] * 700
        rows[0], rows[1] = ".@" + "." * 698, "@@" + "." * 698
        body = {"occupancy": {"rows": rows}, "start": [0.5, 0.5], "goal": [699.5, 699.5],
                "sensor": {"range": 2.0}}  # fmt: skip
        r = httpx.post(f"{base}/v1/navigation", json=body, timeout=60)
        assert r.status_code == 422 and r.json()["type"] == "/problems/solver-timeout", r.text
        assert "D* Lite ran out of its time budget" in r.json()["detail"]


def test_simulate_reaches_the_goal_with_optimal_plans(http: httpx.Client) -> None:
    body = {"truth": {"rows": MAZE}, "start": [0.5, 0.5], "goal": [4.5, 4.5],
            "sensor": {"range": 3.0, "model": "rays"}, "compare": True}  # fmt: skip
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["status"] == "reached" and out["verification"]["ok"]
    assert out["travelled"][0] == [0.5, 0.5] and out["travelled"][-1] == [4.5, 4.5]
    assert out["optimal_length"] == pytest.approx(_grid_length(http, MAZE, [0.5, 0.5], [4.5, 4.5]))
    assert out["length"] >= out["optimal_length"] - 1e-12 and out["replans"] > 0
    steps = np.diff(np.array(out["travelled"]), axis=0)
    assert np.all(np.abs(steps).max(axis=1) == 1.0)
    assert out["length"] == pytest.approx(float(np.sum(np.hypot(steps[:, 0], steps[:, 1]))))
    names = [run["planner"] for run in out["comparison"]]
    assert (
        names == ["dstar_lite", "astar"] and out["expansions"] == out["comparison"][0]["expansions"]
    )
    body["planner"] = "mpgaa_star"
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 200 and r.json()["verification"]["ok"]
    mpgaa = r.json()
    assert [run["planner"] for run in mpgaa["comparison"]] == ["mpgaa_star", "astar"]
    assert mpgaa["diagnostics"]["solver"] == "waypath MPGAA* (numba)"
    assert mpgaa["optimal_length"] == out["optimal_length"]
    assert mpgaa["length"] >= mpgaa["optimal_length"] - 1e-12 and mpgaa["replans"] > 0
    body["planner"] = "astar"
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 200 and r.json()["verification"]["ok"]


def test_simulate_keeps_to_its_time_budget(http: httpx.Client) -> None:
    """maze512 discovered with A* at every replan is seconds of work: 0.3 s stops it."""
    require_data()
    body = {"truth": {"rows": read_map("maze512-1-0.map")}, "start": [481.5, 6.5],
            "goal": [24.5, 511.5], "sensor": {"range": 5.0}, "compare": True,
            "time_budget": 0.3}  # fmt: skip
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 422 and r.json()["type"] == "/problems/solver-timeout", r.text
    # the next request is served as usual
    small = {"truth": {"rows": MAZE}, "start": [0.5, 0.5], "goal": [4.5, 4.5],
             "sensor": {"range": 3.0}}  # fmt: skip
    assert http.post("/v1/navigation/simulate", json=small).status_code == 200


def test_simulate_disc_robot_and_errors(http: httpx.Client) -> None:
    rows = ["." * 12] * 3 + ["....@@@@...."] + ["." * 12] * 4
    body = {"truth": {"rows": rows, "resolution": 0.5}, "robot": {"shape": "circle", "radius": 0.2},
            "start": [0.75, 0.75], "goal": [5.25, 3.25], "sensor": {"range": 2.0}}  # fmt: skip
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["status"] == "reached" and r.json()["verification"]["ok"]
    alias = http.post(
        "/v1/navigation/simulate", json={**body, "robot": {"shape": "disc", "radius": 0.2}}
    )
    assert alias.status_code == 200 and alias.json()["travelled"] == r.json()["travelled"]
    body["sensor"] = {"range": 1.0}
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"][-2:] == ["sensor", "range"]
    body["sensor"] = {"range": 2.0}
    body["truth"] = {"rows": ["..?", "..."]}
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 422 and "unknown" in r.json()["detail"]


def test_potential_field_reports_when_stuck(http: httpx.Client) -> None:
    trap = ["..........", "....@@....", ".....@....", ".....@....", "....@@....", ".........."]
    body = {"truth": {"rows": trap}, "start": [1.5, 2.5], "goal": [8.5, 2.5],
            "sensor": {"range": 3.0}, "planner": "potential_field", "compare": True}  # fmt: skip
    r = http.post("/v1/navigation/simulate", json=body)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["status"] == "stuck" and out["verification"]["ok"]
    assert out["travelled"][-1] != [8.5, 2.5] and "stuck" in " ".join(out["diagnostics"]["notes"])
    assert [run["planner"] for run in out["comparison"]] == ["potential_field", "astar"]


@pytest.mark.parametrize("planner", ["dstar_lite", "mpgaa_star"])
def test_session_discovers_a_movingai_map(http: httpx.Client, planner: str) -> None:
    """Cell by cell with a ray sensor: every repaired path as long as A* on the known map."""
    require_data()
    rows = read_map("arena2.map")
    truth = occupancy_from_rows(rows, 1.0, (0.0, 0.0), 10**7).blocked
    scenario = read_scenarios("arena2.map")[200]  # optimal length 80
    start = [scenario.start[0] + 0.5, scenario.start[1] + 0.5]
    goal = [scenario.goal[0] + 0.5, scenario.goal[1] + 0.5]
    body = {"occupancy": {"rows": rows, "unknown": True}, "start": start, "goal": goal,
            "sensor": {"range": 6.0, "model": "rays"}, "planner": planner}  # fmt: skip
    r = http.post("/v1/navigation", json=body)
    assert r.status_code == 201, r.text
    sid, repairs, cols = r.json()["id"], 0, truth.shape[1]
    x, y = start  # sense before the first step, then after every step
    while True:
        blocked, free = sense(truth, (int(y), int(x)), 6.0, "rays")
        obs = {"blocked": [[c % cols + 0.5, c // cols + 0.5] for c in blocked.tolist()],
               "free": [[c % cols + 0.5, c // cols + 0.5] for c in free.tolist()],
               "position": [x, y]}  # fmt: skip
        r = http.post(f"/v1/navigation/{sid}/observations", json=obs)
        assert r.status_code == 200, r.text
        answer = r.json()
        assert answer["verification"]["ok"] and answer["position"] == [x, y]
        repairs += 1
        if repairs % 20 == 0:
            known = http.get(f"/v1/navigation/{sid}").json()["known"]
            assert answer["length"] == pytest.approx(
                _grid_length(http, known, [x, y], goal), abs=1e-9
            )
        if answer["position"] == goal or repairs > 400:
            break
        x, y = answer["path"][1]
    assert answer["position"] == goal
    http.delete(f"/v1/navigation/{sid}")


def test_ros_occupancy_grid_opens_a_session_with_unknown_cells(http: httpx.Client) -> None:
    # a 4 x 3 ROS grid: -1 unknown, 100 blocked; row 1 is blocked but for its unknown end
    data = [0, 0, 0, 100, 100, -1, 0, 0, 0, -1, -1, -1]
    body = {
        "occupancy": {
            "info": {
                "width": 3,
                "height": 4,
                "resolution": 0.5,
                "origin": {"position": {"x": 1.0, "y": 2.0}},
            },
            "data": data,
        },
        "start": [1.25, 2.25],
        "goal": [1.25, 3.25],
        "sensor": {"range": 1.0, "model": "disc"},
    }
    r = http.post("/v1/navigation", json=body)
    assert r.status_code == 201, r.text
    answer = r.json()
    # around the blocked cells through the unknown one (planned as free), as A* finds it
    rows = ["...", "@@.", "...", "..."]
    assert answer["length"] == pytest.approx(
        _grid_length(http, rows, [0.5, 0.5], [0.5, 2.5]) * 0.5, abs=1e-12
    )
    session = http.get(f"/v1/navigation/{answer['id']}").json()
    assert session["known"][1][2] in "?."
    bad = http.post(
        "/v1/navigation/simulate",
        json={
            "truth": {**body["occupancy"], "data": data[:-1]},
            "start": body["start"],
            "goal": body["goal"],
            "sensor": body["sensor"],
        },
    )
    assert bad.status_code == 422, bad.text
    assert bad.json()["errors"][0]["loc"][:3] == ["body", "truth", "data"]
