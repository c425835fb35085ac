"""ptp, linear, lspb and multi_lspb over real HTTP, including the 422 bodies."""

from __future__ import annotations

import math

import httpx
import pytest

from schemas.examples.trajectories import TRAJECTORY_EXAMPLES
from tests._problems import assert_problem

pytestmark = pytest.mark.http

MINE = ("ptp", "linear", "lspb", "multi_lspb")


def post(http: httpx.Client, body: dict[str, object]) -> httpx.Response:
    return http.post("/v1/trajectories", json=body)


def test_lspb_course_over_http(http: httpx.Client) -> None:
    r = post(
        http,
        {
            "method": "lspb",
            "waypoints": [[15.0], [75.0]],
            "times": [0.0, 3.0],
            "blend_acceleration": [40.0],
            "sample_rate": 10,
        },
    )
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["verification"]["ok"] is True
    assert body["breakpoints"] == pytest.approx([0.0, 0.633975, 2.366025, 3.0], abs=1e-6)
    assert all(len(c) == 1 and len(c[0]) == 3 for c in body["coefficients"])
    assert body["samples"]["t"][-1] == 3.0 and body["samples"]["position"][-1] == [75.0]
    kinds = {c["kind"] for c in body["verification"]["checks"]}
    assert {"boundary", "continuity", "limit", "feasibility"} <= kinds


def test_lspb_too_small_acceleration_is_a_422_with_the_minimum(http: httpx.Client) -> None:
    r = post(
        http,
        {
            "method": "lspb",
            "waypoints": [[0.0, 0.0], [1.0, 60.0]],
            "times": [0.0, 3.0],
            "blend_acceleration": [10.0, 20.0],
        },
    )
    body = assert_problem(r, 422, "infeasible")
    assert body["minimum_acceleration"] == pytest.approx([4.0 / 9.0, 80.0 / 3.0])
    assert body["errors"][0]["loc"] == ["body", "blend_acceleration", 1]
    assert (
        "blend_acceleration[1] = 20 is below the minimum 26.6667 for a 60 rad move in 3 s"
        in (body["detail"])
    )


def test_ptp_without_limits_is_a_clear_422(http: httpx.Client) -> None:
    r = post(http, {"method": "ptp", "waypoints": [[0.0], [1.0]]})
    body = assert_problem(r, 422, "validation")
    assert body["errors"][0]["loc"] == ["body", "limits", "velocity"]


def test_linear_samples_are_the_commands(http: httpx.Client) -> None:
    r = post(
        http,
        {
            "method": "linear",
            "waypoints": [[0.0, 0.0], [1.0, 3.0]],
            "limits": {"velocity": [1.0, 2.0]},
            "sample_rate": 10,
        },
    )
    assert r.status_code == 200, r.text
    samples = r.json()["samples"]
    assert len(samples["t"]) == 16
    for n, row in enumerate(samples["position"]):
        assert row == pytest.approx([n / 15.0, 3.0 * n / 15.0], abs=1e-12)


def test_multi_lspb_course_and_short_segment(http: httpx.Client) -> None:
    body = {
        "method": "multi_lspb",
        "waypoints": [[5.0], [15.0], [40.0]],
        "durations": [1.0, 1.0],
        "blend_acceleration": [80.0],
    }
    r = post(http, body)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["breakpoints"][1] == pytest.approx(0.133975, abs=1e-6)
    assert out["breakpoints"][-2] == pytest.approx(2.0 - 0.387628, abs=1e-6)
    assert not [c for c in out["verification"]["checks"] if c["kind"] == "via"]
    r = post(http, {**body, "blend_acceleration": [[10.0], [80.0], [80.0]]})
    problem = assert_problem(r, 422, "infeasible")
    assert problem["segment"] == 0 and len(problem["minimum_acceleration"]) == 3
    assert problem["errors"][0]["loc"] == ["body", "blend_acceleration", 0, 0]
    assert "segment 0" in problem["detail"]


def test_multi_lspb_pass_through_claims_and_meets_vias(http: httpx.Client) -> None:
    r = post(
        http,
        {
            "method": "multi_lspb",
            "waypoints": [[5.0], [15.0], [40.0]],
            "durations": [1.0, 1.0],
            "blend_acceleration": [400.0],
            "pass_through": True,
        },
    )
    assert r.status_code == 200, r.text
    vias = [c for c in r.json()["verification"]["checks"] if c["kind"] == "via"]
    assert len(vias) == 1 and vias[0]["ok"] and vias[0]["actual"] == pytest.approx(15.0)


def test_an_answer_over_the_polynomial_cap_is_a_413(http: httpx.Client) -> None:
    waypoints = [[math.sin(i * 12.9898 + j * 78.233) for j in range(16)] for i in range(120)]
    r = post(
        http,
        {
            "method": "ptp",
            "waypoints": waypoints,
            "limits": {"velocity": [1.0] * 16, "acceleration": [2.0] * 16},
        },
    )
    body = assert_problem(r, 413, "too-large")
    assert body["limit"] == 50_000
    assert http.get("/livez").status_code == 200


@pytest.mark.parametrize(
    "name", [k for k, v in TRAJECTORY_EXAMPLES.items() if v["value"]["method"] in MINE]
)
def test_my_examples_work(http: httpx.Client, name: str) -> None:
    r = post(http, TRAJECTORY_EXAMPLES[name]["value"])
    assert r.status_code == 200, r.text
    assert r.json()["verification"]["ok"] is True
