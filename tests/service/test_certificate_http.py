"""The two ill-conditioned requests of issue 15 over HTTP: true numbers or an honest 422."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

from tests._problems import assert_problem
from tests.solvers._certificate_oracle import reverify

pytestmark = pytest.mark.http

QUINTIC: dict[str, Any] = {
    "method": "quintic",
    "waypoints": [[0.0], [1.0], [1.5], [0.0]],
    "durations": [1, 1e-6, 1],
}
TWO_JOINTS = {**QUINTIC, "waypoints": [[0, 0], [1, 2], [1.5, -1], [0, 3]]}
FAST_CUBIC = {
    "method": "cubic",
    "waypoints": [[0.0], [1.0]],
    "durations": [1e3],
    "velocities": [[1e6], [1e6]],
}


@pytest.mark.parametrize("body", [QUINTIC, TWO_JOINTS])
def test_quintic_over_six_decades_is_an_honest_422(
    http: httpx.Client, body: dict[str, Any]
) -> None:
    problem = assert_problem(http.post("/v1/trajectories", json=body), 422, "verification-failed")
    detail = problem["detail"]
    assert "boundary position of joint 0 at t = 2" in detail
    assert "tolerance 1.5e-06" in detail or "tolerance 3e-06" in detail
    assert "ill-conditioned" in detail
    first = problem["failed_checks"][0]
    assert first["tolerance"] <= 1e-6 * 3 and first["residual"] > first["tolerance"]
    # not strict: the same answer, every number true to its stated error
    r = http.post("/v1/trajectories", json={**body, "strict": False})
    assert r.status_code == 200, r.text
    answer = r.json()
    assert answer["verification"]["ok"] is False
    report = reverify(answer)
    assert report.checks > 10 and not report.problems, report.problems


def test_fast_cubic_states_the_tolerance_it_meets(http: httpx.Client) -> None:
    r = http.post("/v1/trajectories", json=FAST_CUBIC)
    assert r.status_code == 200, r.text
    answer = r.json()
    end = next(
        c
        for c in answer["verification"]["checks"]
        if c["kind"] == "boundary" and c["quantity"] == "position" and c["t"] == 1000.0
    )
    # the end is 1.7e-7 from 1.0: true (to its error), and within the tolerance it states
    assert 1e-7 < end["residual"] <= end["tolerance"] <= 1e-6 and end["error"] < 1e-12
    assert answer["verification"]["tolerance"] == 1e-9  # the base, not what was applied
    report = reverify(answer)
    assert not report.problems, report.problems
