"""POST /v1/plans over real HTTP: every answer re-checked from its JSON with shapely."""

from __future__ import annotations

import math
from typing import Any

import httpx
import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import unary_union

from schemas.examples.plans import PLAN_EXAMPLES

pytestmark = pytest.mark.http


def _obstacles(request: dict[str, Any]) -> Any:
    shapes = []
    for o in request.get("obstacles", []):
        if o["type"] == "polygon":
            shapes.append(Polygon(o["vertices"]))
        elif o["type"] == "circle":
            shapes.append(Point(o["center"]).buffer(o["radius"], 256))
        else:
            w, h = o["size"]
            c, s = math.cos(o.get("angle", 0.0)), math.sin(o.get("angle", 0.0))
            cx, cy = o["center"]
            corners = [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]
            shapes.append(Polygon([(cx + c * u - s * v, cy + s * u + c * v) for u, v in corners]))
    if "occupancy" in request:
        occ = request["occupancy"]
        r = occ["resolution"]
        ox, oy = occ["origin"]
        for i, row in enumerate(occ["rows"]):
            for j, ch in enumerate(row):
                if ch not in ".GS":
                    shapes.append(box(ox + j * r, oy + i * r, ox + (j + 1) * r, oy + (i + 1) * r))
    return unary_union(shapes)


def _evaluate(traj: dict[str, Any], t: np.ndarray, derivative: int = 0) -> np.ndarray:
    breaks = np.asarray(traj["breakpoints"])
    coeffs = np.asarray(traj["coefficients"])
    seg = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, len(breaks) - 2)
    tau = t - breaks[seg]
    c = coeffs[seg]
    for _ in range(derivative):
        c = c[:, :, 1:] * np.arange(1, c.shape[2])
    return np.einsum("njk,nk->nj", c, tau[:, None] ** np.arange(c.shape[2]))


def _footprint(robot: dict[str, Any], x: float, y: float, theta: float) -> Any:
    shape = robot.get("shape", "point")
    if shape in ("point", "circle"):
        return Point(x, y)  # a disc robot: its centre, the radius subtracted below
    half = robot["length"] / 2
    c, s = math.cos(theta), math.sin(theta)
    if shape == "rod":
        return LineString([(x - c * half, y - s * half), (x + c * half, y + s * half)])
    hw = robot["width"] / 2
    corners = [(-half, -hw), (half, -hw), (half, hw), (-half, hw)]
    return Polygon([(x + c * u - s * v, y + s * u + c * v) for u, v in corners])


@pytest.mark.parametrize("name", sorted(PLAN_EXAMPLES))
def test_plan_examples_hold_when_checked_independently(http: httpx.Client, name: str) -> None:
    request = PLAN_EXAMPLES[name]["value"]
    r = http.post("/v1/plans", json=request)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    kinds = {c["kind"] for c in body["verification"]["checks"]}
    assert {"boundary", "limit", "clearance", "continuity"} <= kinds
    traj = body["trajectory"]
    dims = len(request["start"])
    t = np.linspace(traj["breakpoints"][0], traj["breakpoints"][-1], 3000)
    q = _evaluate(traj, t)
    # start and goal exact, the path and the smoothed path end there too
    assert np.allclose(q[0], request["start"], atol=1e-9)
    assert np.allclose(q[-1], request["goal"], atol=1e-9)
    for key in ("path", "smoothed_path"):
        assert body[key][0] == request["start"] and body[key][-1] == request["goal"]
    # limits, by dense sampling (never above the limit)
    for d, name_ in ((1, "velocity"), (2, "acceleration")):
        peak = np.max(np.abs(_evaluate(traj, t, d)), axis=0)
        assert np.all(peak <= np.asarray(request["limits"][name_]) * (1 + 1e-7))
    # clearance, by dense sampling with shapely against the exact obstacles
    obstacles = _obstacles(request)
    robot = request.get("robot", {"shape": "point"})
    heading = robot.get("heading", 0.0)
    clearance = request.get("clearance", 0.0)
    gaps = [
        obstacles.distance(_footprint(robot, p[0], p[1], p[2] if dims == 3 else heading))
        - (robot.get("radius", 0.0) if robot.get("shape") == "circle" else 0.0)
        for p in q[::5]
    ]
    assert min(gaps) >= clearance - 1e-3
    assert body["min_clearance"] <= min(gaps) + 1e-2


def test_plan_limits_must_match_the_coordinates(http: httpx.Client) -> None:
    request = {
        **PLAN_EXAMPLES["grid_disc_robot"]["value"],
        "limits": {"velocity": [1.0, 1.0, 1.0], "acceleration": [1.0, 1.0, 1.0]},
    }
    r = http.post("/v1/plans", json=request)
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["loc"][:3] == ["body", "limits", "velocity"]


def test_plan_without_limits_is_refused(http: httpx.Client) -> None:
    request = dict(PLAN_EXAMPLES["grid_disc_robot"]["value"])
    request.pop("limits")
    r = http.post("/v1/plans", json=request)
    assert r.status_code == 422
    assert any("limits" in e["loc"] for e in r.json()["errors"])
