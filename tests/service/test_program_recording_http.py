"""Teaching by demonstration: ``POST /v1/programs/{id}/recording`` over HTTP."""

from __future__ import annotations

from typing import Any

import httpx
import numpy as np
import pytest

from schemas.examples.programs import RECORDING_EXAMPLES

pytestmark = pytest.mark.http


def _evaluate(answer: dict[str, Any], times: np.ndarray) -> np.ndarray:
    """Positions of the answer at ``times`` (numpy's polyval, segment by bisection)."""
    b = np.array(answer["breakpoints"])
    c = np.array(answer["coefficients"])  # (M, dof, K) ascending
    m = np.clip(np.searchsorted(b, times, side="right") - 1, 0, len(c) - 1)
    out = np.empty((times.size, c.shape[1]))
    for i, (segment, t) in enumerate(zip(m, times, strict=True)):
        for j in range(c.shape[1]):
            out[i, j] = np.polyval(c[segment, j, ::-1], t - b[segment])
    return out


def _program(http: httpx.Client, dof: int) -> str:
    r = http.post("/v1/programs", json={"name": "demo", "dof": dof})
    assert r.status_code == 201
    return str(r.json()["id"])


def test_recording_is_within_tolerance_and_replays_as_stored(http: httpx.Client) -> None:
    body = RECORDING_EXAMPLES["two_joint_demonstration"]["value"]
    pid = _program(http, 2)
    r = http.post(f"/v1/programs/{pid}/recording", json=body)
    assert r.status_code == 201, r.text
    answer = r.json()
    assert answer["verification"]["ok"] and answer["readings"] == 41
    times, positions = np.array(body["times"]), np.array(body["positions"])
    gaps = np.abs(_evaluate(answer, times) - positions)
    assert gaps.max() <= body["tolerance"] * (1 + 1e-9)
    assert answer["max_deviation"] == pytest.approx(gaps.max(axis=0).tolist(), abs=1e-12)
    checks = [
        c
        for c in answer["verification"]["checks"]
        if c["quantity"] == "deviation from the readings"
    ]
    assert len(checks) == 2 and all(c["ok"] for c in checks)
    continuity = {
        c["quantity"] for c in answer["verification"]["checks"] if c["kind"] == "continuity"
    }
    assert continuity <= {"position", "velocity", "acceleration"}
    stored = http.get(f"/v1/trajectories/{answer['id']}")
    assert stored.status_code == 200 and stored.json()["coefficients"] == answer["coefficients"]
    table = http.get(f"/v1/trajectories/{answer['id']}/table", params={"rate": 10})
    assert table.status_code == 200


def test_twenty_thousand_noisy_readings(http: httpx.Client) -> None:
    rng = np.random.default_rng(5)
    times = np.linspace(0.0, 20.0, 20_000)
    truth = np.sin(times) + 0.05 * times
    readings = truth + rng.normal(0.0, 2e-4, times.size)
    pid = _program(http, 1)
    body = {"times": times.tolist(), "positions": readings[:, None].tolist(), "tolerance": 1e-3}
    r = http.post(f"/v1/programs/{pid}/recording", json=body)
    assert r.status_code == 201, r.text
    answer = r.json()
    gaps = np.abs(_evaluate(answer, times)[:, 0] - readings)
    assert gaps.max() <= 1e-3 * (1 + 1e-9) and answer["verification"]["ok"]
    assert len(answer["coefficients"]) < 2_000  # far fewer pieces than readings


def test_recording_errors(http: httpx.Client) -> None:
    pid = _program(http, 2)
    good = RECORDING_EXAMPLES["two_joint_demonstration"]["value"]
    r = http.post(f"/v1/programs/{pid}/recording", json={**good, "positions": [[0.0]] * 41})
    assert r.status_code == 422 and r.json()["errors"][0]["loc"][1:] == ["positions", 0]
    times = list(good["times"])
    times[5] = times[4]
    r = http.post(f"/v1/programs/{pid}/recording", json={**good, "times": times})
    assert r.status_code == 422 and "increase strictly" in r.json()["detail"]
    r = http.post("/v1/programs/none/recording", json=good)
    assert r.status_code == 404
