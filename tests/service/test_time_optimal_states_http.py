"""time_optimal between any two states over real HTTP: accelerations and sync = phase."""

from __future__ import annotations

import httpx
import pytest

pytestmark = pytest.mark.http

LIMITS = {"velocity": [1.0, 1.0], "acceleration": [1.0, 1.0], "jerk": [2.0, 2.0]}


def test_any_start_and_goal_state_is_planned_and_certified(http: httpx.Client) -> None:
    body = {
        "method": "time_optimal",
        "waypoints": [[0.0, 0.0], [1.0, -0.5]],
        "velocities": [[1.5, -0.2], [0.3, 0.0]],  # joint 0 starts above its velocity limit
        "accelerations": [[0.5, -0.4], [0.2, 0.0]],
        "limits": LIMITS,
    }
    r = http.post("/v1/trajectories", json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"] is True
    end = answer["breakpoints"][-1]
    accelerations = {
        (c["joint"], c["t"]): c["actual"]
        for c in answer["verification"]["checks"]
        if c["kind"] == "boundary" and c["quantity"] == "acceleration"
    }
    assert accelerations[(0, 0.0)] == pytest.approx(0.5, abs=1e-9)
    assert accelerations[(0, end)] == pytest.approx(0.2, abs=1e-9)
    assert any("braked back within them" in n for n in answer["diagnostics"]["notes"])


@pytest.mark.parametrize("parallel", [True, False])
def test_sync_phase_keeps_the_joints_on_a_line_or_says_why_not(
    http: httpx.Client, parallel: bool
) -> None:
    body = {
        "method": "time_optimal",
        "waypoints": [[0.0, 0.0], [2.0, 1.0]],
        "velocities": [[0.2, 0.1 if parallel else 0.0], [0.0, 0.0]],
        "limits": LIMITS,
        "sync": "phase",
        "sample_rate": 20,
    }
    r = http.post("/v1/trajectories", json=body)
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"] is True
    positions = answer["samples"]["position"]
    off_line = max(abs(q0 - 2.0 * q1) for q0, q1 in positions)
    fell_back = any("fell back to sync = time" in n for n in answer["diagnostics"]["notes"])
    if parallel:
        assert off_line < 1e-9 and not fell_back
    else:
        assert fell_back and off_line > 1e-3
