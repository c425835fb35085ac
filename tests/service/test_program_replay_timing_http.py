"""Every replay method honours the replay's ``start_time`` and ``speed`` (over HTTP)."""

from __future__ import annotations

from typing import Any

import httpx
import numpy as np
import pytest

from schemas.trajectories import TrajectoryMethod
from solvers.trajectory import LIMIT_DRIVEN, TRAJECTORY_METHODS

pytestmark = pytest.mark.http

METHODS: tuple[str, ...] = TrajectoryMethod.__args__  # type: ignore[attr-defined]
POINTS = [[0.0, 0.0], [1.0, 0.5], [0.2, 1.5]]


def _replay(http: httpx.Client, method: str, **fields: Any) -> dict[str, Any]:
    # linear cannot keep an acceleration limit (its velocity jumps): velocity only for it
    limits = {"velocity": [1.0, 1.0]}
    if method != "linear":
        limits["acceleration"] = [2.0, 2.0]
    program = http.post(
        "/v1/programs", json={"name": method, "dof": 2, "speed": 0.5, "limits": limits}
    ).json()
    for point in POINTS:
        assert http.post(
            f"/v1/programs/{program['id']}/points", json={"positions": point}
        ).is_success
    body: dict[str, Any] = {"method": method, **fields}
    if method in ("lspb", "multi_lspb"):
        body["blend_acceleration"] = [2.0, 2.0]
    r = http.post(f"/v1/programs/{program['id']}/replay", json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"]
    return dict(answer)


def _peak_velocity(answer: dict[str, Any]) -> float:
    return max(
        c["actual"]
        for c in answer["verification"]["checks"]
        if c["kind"] == "limit" and c["quantity"] == "velocity"
    )


@pytest.mark.parametrize("method", METHODS)
def test_start_time_and_speed(http: httpx.Client, method: str) -> None:
    base = _replay(http, method)
    late = _replay(http, method, start_time=5.0)
    slow = _replay(http, method, start_time=5.0, speed=0.25)
    assert base["breakpoints"][0] == 0.0
    assert late["breakpoints"][0] == 5.0 and slow["breakpoints"][0] == 5.0
    # the same motion, 5 s later
    assert late["duration"] == pytest.approx(base["duration"], rel=1e-12)
    assert [b - 5.0 for b in late["breakpoints"]] == pytest.approx(base["breakpoints"], abs=1e-12)
    np.testing.assert_allclose(late["coefficients"], base["coefficients"], rtol=1e-9, atol=1e-12)
    for check in late["verification"]["checks"]:
        if check["t"] is not None:
            assert 5.0 - 1e-12 <= check["t"] <= late["breakpoints"][-1] + 1e-12
    if TRAJECTORY_METHODS.info(method).has(LIMIT_DRIVEN):
        # speed caps every joint's velocity: slower and within it
        assert _peak_velocity(slow) <= 0.25 * (1 + 1e-9)
        assert slow["duration"] > base["duration"]
    else:
        # a move takes max_j |dq_j| / speed: 1.0 and 1.0 rad at 0.25 rad/s
        assert slow["duration"] == pytest.approx(8.0, rel=1e-12)
        assert base["duration"] == pytest.approx(4.0, rel=1e-12)


@pytest.mark.parametrize("method", METHODS)
def test_a_point_taught_twice_is_a_dwell(http: httpx.Client, method: str) -> None:
    """The robot waits ``dwell`` seconds at a repeated point: position held, at rest."""
    limits = {"velocity": [1.0, 1.0]} if method == "linear" else {"velocity": [1.0, 1.0],
              "acceleration": [2.0, 2.0]}  # fmt: skip
    program = http.post(
        "/v1/programs", json={"name": "dwell", "dof": 2, "speed": 0.5, "limits": limits}
    ).json()
    taught = [POINTS[0], POINTS[1], POINTS[1], POINTS[2]]
    for point in taught:
        assert http.post(
            f"/v1/programs/{program['id']}/points", json={"positions": point}
        ).is_success
    body: dict[str, Any] = {"method": method, "dwell": 1.5, "start_time": 2.0, "sample_rate": 50.0}
    if method in ("lspb", "multi_lspb"):
        body["blend_acceleration"] = [2.0, 2.0]
    r = http.post(f"/v1/programs/{program['id']}/replay", json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"] and answer["breakpoints"][0] == 2.0
    t = np.array(answer["samples"]["t"])
    position = np.array(answer["samples"]["position"])
    velocity = np.array(answer["samples"]["velocity"])
    arrive = min(b for b in answer["breakpoints"] if np.allclose(_at(answer, b), POINTS[1]))
    held = (t > arrive) & (t < arrive + 1.5)  # linear jumps in velocity at the ends
    assert held.sum() >= 70  # 1.5 s at 50 Hz, ends excluded
    np.testing.assert_allclose(position[held], np.tile(POINTS[1], (held.sum(), 1)), atol=1e-12)
    np.testing.assert_allclose(velocity[held], 0.0, atol=1e-12)
    np.testing.assert_allclose(position[-1], POINTS[2], atol=1e-12)
    assert "dwell" in answer["diagnostics"]["formulation"]


def _at(answer: dict[str, Any], time: float) -> list[float]:
    """Position at a breakpoint, from the coefficients."""
    b = answer["breakpoints"]
    m = min(range(len(b) - 1), key=lambda k: abs(b[k] - time))
    if b[m] != time:
        m = max(k for k in range(len(b) - 1) if b[k] <= time)
    tau = time - b[m]
    return [sum(c * tau**k for k, c in enumerate(row)) for row in answer["coefficients"][m]]


def test_each_repeated_point_carries_its_own_dwell(http: httpx.Client) -> None:
    """Two repetitions: one with its own dwell (0.4 s), one with the replay's (2 s)."""
    program = http.post("/v1/programs", json={"name": "dwells", "dof": 2, "speed": 0.5}).json()
    taught: list[dict[str, Any]] = [
        {"positions": POINTS[0]},
        {"positions": POINTS[1]},
        {"positions": POINTS[1], "dwell": 0.4},
        {"positions": POINTS[2]},
        {"positions": POINTS[2]},
        {"positions": POINTS[0]},
    ]
    for point in taught:
        assert http.post(f"/v1/programs/{program['id']}/points", json=point).is_success
    stored = http.get(f"/v1/programs/{program['id']}").json()
    assert [p["dwell"] for p in stored["points"]] == [None, None, 0.4, None, None, None]
    r = http.post(f"/v1/programs/{program['id']}/replay", json={"method": "cubic", "dwell": 2.0})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"]
    b = answer["breakpoints"]
    held = [
        (b[k], b[k + 1])
        for k in range(len(b) - 1)
        if np.allclose(_at(answer, b[k]), _at(answer, b[k + 1]), atol=0.0)
        and all(abs(c) == 0.0 for row in answer["coefficients"][k] for c in row[1:])
    ]
    # the moves take max |dq| / 0.5: 2 s, 2 s, 3 s; the holds in between 0.4 s and 2 s
    assert [round(t1 - t0, 12) for t0, t1 in held] == [0.4, 2.0]
    assert held[0][0] == pytest.approx(2.0, abs=1e-12)
    assert held[1][0] == pytest.approx(2.0 + 0.4 + 2.0, abs=1e-12)
    assert b[-1] == pytest.approx(2.0 + 0.4 + 2.0 + 2.0 + 3.0, abs=1e-12)
    assert "0.4, 2 s" in answer["diagnostics"]["formulation"]


def test_a_point_dwell_is_a_duration(http: httpx.Client) -> None:
    program = http.post("/v1/programs", json={"name": "bad", "dof": 2, "speed": 0.5}).json()
    r = http.post(
        f"/v1/programs/{program['id']}/points", json={"positions": POINTS[0], "dwell": -1.0}
    )
    assert r.status_code == 422
    assert "dwell" in r.text
