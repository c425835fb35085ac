"""A ROS nav_msgs/OccupancyGrid body is accepted wherever `occupancy` is, cell for cell."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

from schemas.examples.paths import PATH_EXAMPLES

pytestmark = pytest.mark.http

ROWS = PATH_EXAMPLES["grid_occupancy"]["value"]["occupancy"]["rows"]


def _ros(rows: list[str], resolution: float, origin: list[float], **extra: Any) -> dict[str, Any]:
    data = [100 if ch == "@" else -1 if ch == "?" else 0 for row in rows for ch in row]
    info = {
        "width": len(rows[0]),
        "height": len(rows),
        "resolution": resolution,
        "origin": {
            "position": {"x": origin[0], "y": origin[1], "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
        },
    }
    return {"header": {"frame_id": "map"}, "info": info, "data": data, **extra}


def _request(occupancy: dict[str, Any], **extra: Any) -> dict[str, Any]:
    base = dict(PATH_EXAMPLES["grid_occupancy"]["value"])
    return dict(base, occupancy=occupancy, **extra)


@pytest.mark.parametrize("endpoint", ["/v1/paths", "/v1/plans"])
def test_ros_grid_gives_the_same_answer_as_the_rows(http: httpx.Client, endpoint: str) -> None:
    resolution, origin = 0.5, [-1.0, 2.0]
    rows_form = {"rows": ROWS, "resolution": resolution, "origin": origin}
    base = dict(PATH_EXAMPLES["grid_occupancy"]["value"])
    scale = [
        [c * resolution + o for c, o in zip(p, origin, strict=True)]
        for p in (base["start"], base["goal"])
    ]
    extra = {"start": scale[0], "goal": scale[1]}
    if endpoint == "/v1/plans":
        extra["limits"] = {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0]}
    a = http.post(endpoint, json=_request(rows_form, **extra))
    b = http.post(endpoint, json=_request(_ros(ROWS, resolution, origin), **extra))
    assert a.status_code == 200, a.text
    assert b.status_code == 200, b.text
    assert a.json()["path"] == b.json()["path"]
    assert a.json()["length"] == b.json()["length"]


def test_threshold_and_unknown_cells(http: httpx.Client) -> None:
    # a 3 x 3 world whose middle row is a wall of 60s with one unknown cell
    rows = ["...", "...", "..."]
    grid = _ros(rows, 1.0, [0.0, 0.0])
    grid["data"][3:6] = [60, 60, 60]
    body = {"method": "grid", "occupancy": grid, "start": [0.5, 0.5], "goal": [2.5, 2.5]}
    assert http.post("/v1/paths", json=body).status_code == 200  # 60 < 65: free
    body["occupancy"] = dict(grid, threshold=50)
    r = http.post("/v1/paths", json=body)
    assert r.status_code == 422 and r.json()["type"] == "/problems/no-path"
    grid["data"][3:6] = [0, -1, 0]
    body["occupancy"] = grid
    path = http.post("/v1/paths", json=body).json()["path"]
    assert [1.5, 1.5] not in path  # the unknown cell is blocked for a path


@pytest.mark.parametrize(
    ("change", "where"),
    [
        (lambda g: g["data"].pop(), "data"),
        (lambda g: g["info"]["origin"]["orientation"].update(z=0.3827, w=0.9239), "orientation"),
        (lambda g: g["data"].__setitem__(0, 101), "data"),
        (lambda g: g.update(unknown_key=1), "unknown_key"),
    ],
)
def test_bad_ros_grids_are_422_naming_the_field(
    http: httpx.Client, change: Any, where: str
) -> None:
    grid = _ros(ROWS, 1.0, [0.0, 0.0])
    change(grid)
    r = http.post("/v1/paths", json=_request(grid))
    assert r.status_code == 422, r.text
    assert where in r.text


def test_plot_of_a_ros_grid_request(http: httpx.Client) -> None:
    request = _request(_ros(ROWS, 1.0, [0.0, 0.0]))
    answer = http.post("/v1/paths", json=request).json()
    r = http.post("/v1/plots", json=dict(answer, request=request))
    assert r.status_code == 200 and b"<image" in r.content
