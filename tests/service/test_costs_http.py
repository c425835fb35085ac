"""Cost estimates before solving, for every expensive planner (issue 12 §5), over HTTP.

One server on loopback with a 2 s ``solve_timeout`` and ``max_work_per_second``
500: the cap is 1000 units (about 1 s of one core) per call, so each request
below that the estimate finds too large is refused with a 413 naming the
estimate, the cap and the setting, before it takes a planner slot; the same
request made small is served. Nothing asserts a time.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from tests._server import running_server

pytestmark = pytest.mark.http

SOLVE_TIMEOUT = 2.0
WORK_PER_SECOND = 500.0
CAP = WORK_PER_SECOND * SOLVE_TIMEOUT


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[httpx.Client]:
    folder: Path = tmp_path_factory.mktemp("costs")
    with (
        running_server(
            folder / "c.sqlite3",
            folder / "uvicorn.log",
            WAYPATH_PLANNER_WORKERS="1",
            WAYPATH_SOLVE_TIMEOUT=str(SOLVE_TIMEOUT),
            WAYPATH_MAX_WORK_PER_SECOND=str(WORK_PER_SECOND),
        ) as base,
        httpx.Client(base_url=base, timeout=30.0) as http,
    ):
        yield http


def _refused(answer: httpx.Response, estimate: float, loc: str, limit: float = CAP) -> None:
    assert answer.status_code == 413, answer.text
    body = answer.json()
    assert body["type"] == "/problems/too-large"
    assert body["limit"] == pytest.approx(limit)
    assert body["estimate"] == pytest.approx(estimate)
    assert body["estimate"] > body["limit"]
    assert "max_work_per_second" in body["detail"]
    assert f"{estimate:,.0f}" in body["detail"]
    assert body["errors"][0]["loc"] == ["body", loc]


def _walk(waypoints: int, joints: int) -> list[list[float]]:
    rng = np.random.default_rng(waypoints)
    return np.cumsum(rng.uniform(-0.5, 0.5, (waypoints, joints)), axis=0).tolist()


def _zigzag(vertices: int) -> dict[str, Any]:
    """A star polygon of ``vertices`` corners about (50, 50): the visibility worst case."""
    points = [
        [
            50.0 + 30.0 * (1.0 if k % 2 == 0 else 0.6) * math.cos(2 * math.pi * k / vertices),
            50.0 + 30.0 * (1.0 if k % 2 == 0 else 0.6) * math.sin(2 * math.pi * k / vertices),
        ]
        for k in range(vertices)
    ]
    return {"type": "polygon", "vertices": points}


def _path(method: str, obstacles: list[dict[str, Any]], **fields: Any) -> dict[str, Any]:
    return {
        "method": method,
        "bounds": [0.0, 0.0, 100.0, 100.0],
        "obstacles": obstacles,
        "robot": {"shape": "point"},
        "start": [1.0, 1.0],
        "goal": [99.0, 99.0],
        **fields,
    }


def test_time_optimal_through_many_waypoints_is_refused(client: httpx.Client) -> None:
    limits = {"velocity": [2.0] * 6, "acceleration": [5.0] * 6}
    body = {"method": "time_optimal", "waypoints": _walk(200, 6), "limits": limits}
    _refused(client.post("/v1/trajectories", json=body), 200 * (7 + 0.5 * 6), "waypoints")
    small = dict(body, waypoints=_walk(5, 6))
    assert client.post("/v1/trajectories", json=small).status_code == 200


def test_a_cubic_of_1000_by_16_is_refused(client: httpx.Client) -> None:
    body = {"method": "cubic", "waypoints": _walk(1000, 16), "times": list(range(1000))}
    _refused(client.post("/v1/trajectories", json=body), 0.25 * 1000 * 16, "waypoints")


def test_visibility_among_many_vertices_is_refused(client: httpx.Client) -> None:
    body = _path("visibility", [_zigzag(400)])
    _refused(client.post("/v1/paths", json=body), 0.02 * 400**2, "obstacles")
    assert client.post("/v1/paths", json=_path("visibility", [_zigzag(40)])).status_code == 200


def test_a_time_budget_lowers_the_cap(client: httpx.Client) -> None:
    body = _path("visibility", [_zigzag(120)], time_budget=0.5)  # 288 units over a 250 cap
    _refused(client.post("/v1/paths", json=body), 0.02 * 120**2, "obstacles", limit=250.0)
    assert client.post("/v1/paths", json=dict(body, time_budget=2.0)).status_code == 200


def test_a_fine_quadtree_around_a_long_boundary_is_refused(client: httpx.Client) -> None:
    body = _path("quadtree", [_zigzag(200)], resolution=0.1)
    answer = client.post("/v1/paths", json=body)
    assert answer.status_code == 413, answer.text
    assert answer.json()["errors"][0]["loc"] == ["body", "resolution"]
    coarse = _path("quadtree", [_zigzag(200)], resolution=2.0)
    assert client.post("/v1/paths", json=coarse).status_code in (200, 422)


def test_potential_field_among_many_obstacles_is_refused(client: httpx.Client) -> None:
    rng = np.random.default_rng(3)
    boxes = [
        {"type": "box", "center": rng.uniform(5, 95, 2).tolist(), "size": [1.0, 1.0]}
        for _ in range(200)
    ]
    body = _path("potential_field", boxes)
    _refused(client.post("/v1/paths", json=body), 20_000 * (0.04 + 1e-4 * 800), "obstacles")
    fewer = _path("potential_field", boxes, options={"max_iterations": 2000})
    assert client.post("/v1/paths", json=fewer).status_code in (200, 422)  # a path or NoPath


def test_a_plan_is_estimated_like_its_path(client: httpx.Client) -> None:
    limits = {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0]}
    body = dict(_path("visibility", [_zigzag(400)]), limits=limits)
    _refused(client.post("/v1/plans", json=body), 0.02 * 400**2, "obstacles")


def test_a_long_time_optimal_replay_is_refused(client: httpx.Client) -> None:
    limits = {"velocity": [1.0] * 6, "acceleration": [2.0] * 6}
    program = client.post(
        "/v1/programs", json={"name": "long", "dof": 6, "speed": 1.0, "limits": limits}
    ).json()
    for row in _walk(150, 6):
        point = client.post(f"/v1/programs/{program['id']}/points", json={"positions": row})
        assert point.is_success, point.text
    replay = f"/v1/programs/{program['id']}/replay"
    _refused(client.post(replay, json={"method": "time_optimal"}), 150 * 10.0, "waypoints")
    # a cubic replay of the same program is cheap (0.25 x 150 x 6 units): it is planned
    answer = client.post(replay, json={"method": "cubic", "speed": 0.05})
    assert answer.status_code == 200, answer.text


def _simulate(side: int, sensor_range: float) -> dict[str, Any]:
    """A free ``side x side`` map, corner to corner (``side - 1`` steps at the least)."""
    return {
        "truth": {"rows": ["." * side] * side},
        "start": [0.5, 0.5],
        "goal": [side - 0.5, side - 0.5],
        "sensor": {"range": sensor_range},
    }


def test_a_simulation_sensing_a_large_map_at_every_step_is_refused(client: httpx.Client) -> None:
    reach = math.hypot(600, 600) + 1.0  # a range past the diagonal sees the whole map
    estimate = 600 * 600 / 8000 + 599 * math.pi * reach**2 / 5e5
    answer = client.post("/v1/navigation/simulate", json=_simulate(600, 2000.0))
    assert answer.status_code == 413, answer.text
    body = answer.json()
    assert body["type"] == "/problems/too-large"
    assert body["limit"] == pytest.approx(CAP) and body["estimate"] == pytest.approx(estimate)
    assert "max_work_per_second" in body["detail"] and f"{estimate:,.0f}" in body["detail"]
    assert body["errors"][0]["loc"] == ["body", "sensor", "range"]
    # the same map with a short sensor is served
    small = client.post("/v1/navigation/simulate", json=_simulate(600, 3.0))
    assert small.status_code == 200, small.text[:300]
    assert small.json()["status"] == "reached"


def test_a_sensor_range_past_the_map_is_served_as_the_map_diagonal(client: httpx.Client) -> None:
    # (2 x 1e6 + 1)^2 sensor offsets would not fit in memory; the diagonal's are the same cells
    far = client.post("/v1/navigation/simulate", json=_simulate(40, 1e6))
    assert far.status_code == 200, far.text[:300]
    near = client.post("/v1/navigation/simulate", json=_simulate(40, math.hypot(40, 40) + 1.0))
    assert near.status_code == 200, near.text[:300]
    keys = ("status", "travelled", "length", "replans", "expansions")
    assert {k: far.json()[k] for k in keys} == {k: near.json()[k] for k in keys}
    assert far.json()["verification"]["ok"] is True


def _arm(objects: int, boxes: int) -> dict[str, Any]:
    """A Panda plan among ``objects`` MoveIt collision objects of ``boxes`` small boxes each."""
    rng = np.random.default_rng(objects * boxes)
    world = [
        {
            "id": f"o{k}",
            "primitives": [{"type": "box", "dimensions": [0.02, 0.02, 0.02]}] * boxes,
            "primitive_poses": [
                {"position": rng.uniform([0.5, -0.8, 0.0], [0.9, 0.8, 0.3]).tolist()}
                for _ in range(boxes)
            ],
        }
        for k in range(objects)
    ]
    return {
        "robot": {"preset": "panda"},
        "scene": {"collision_objects": world},
        "start": [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
        "goal": [1.0, -0.5, 0.3, -2.0, 0.2, 1.8, 0.5],
    }


def test_an_arm_plan_among_thousands_of_primitives_is_refused(client: httpx.Client) -> None:
    # 3,072 boxes: 0.35 units each (measured 0.31 to 0.35 ms a primitive)
    _refused(client.post("/v1/plans/arm", json=_arm(256, 12)), 0.35 * 3072, "scene")
    # the same scene with one box an object is planned
    small = client.post("/v1/plans/arm", json=_arm(256, 1))
    assert small.status_code == 200, small.text[:300]
    assert small.json()["verification"]["ok"] is True
