"""Answers over HTTP: Server-Timing phases, the answer byte cap, /livez during large answers."""

from __future__ import annotations

import concurrent.futures
import math
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from schemas.trajectories import TrajectoryResponse
from service.timing import parse_server_timing, server_timing
from solvers.trajectory.sampling import BYTES_PER_NUMBER
from tests._server import running_server

pytestmark = pytest.mark.http

PHASES = ("receive", "parse", "validate", "queue", "plan", "serialize")


def _cubic(dof: int, sample_rate: float, duration: float = 1.0) -> dict[str, object]:
    return {
        "method": "cubic",
        "waypoints": [[0.0] * dof, [0.5 + 0.01 * j for j in range(dof)]],
        "times": [0.0, duration],
        "sample_rate": sample_rate,
    }


def test_server_timing_parses_back_what_the_service_writes() -> None:
    written = server_timing({"parse": 0.0125, "plan": 3.5, "total": 12.0})
    assert parse_server_timing(written) == {"parse": 0.013, "plan": 3.5, "total": 12.0}


def test_every_phase_is_in_server_timing_and_they_fit_in_the_total(http: httpx.Client) -> None:
    answer = http.post("/v1/trajectories", json=_cubic(2, 10.0))
    assert answer.status_code == 200
    phases = parse_server_timing(answer.headers["server-timing"])
    assert set(PHASES) <= set(phases)
    assert all(ms >= 0 for ms in phases.values())
    inside = sum(phases[name] for name in PHASES)
    assert inside <= phases["total"] + 0.01  # each phase is a piece of the request's time
    assert phases["plan"] > 0 and phases["parse"] > 0


def test_a_refused_request_is_timed_as_far_as_it_went(http: httpx.Client) -> None:
    answer = http.post("/v1/trajectories", json={"method": "cubic", "waypoints": [[0.0]]})
    assert answer.status_code == 422
    phases = parse_server_timing(answer.headers["server-timing"])
    assert "parse" in phases and "plan" not in phases


def test_the_answer_is_the_documented_schema(http: httpx.Client) -> None:
    answer = http.post("/v1/trajectories", json=_cubic(3, 50.0))
    assert answer.headers["content-type"] == "application/json"
    model = TrajectoryResponse.model_validate_json(answer.content)
    assert model.samples is not None
    rows = len(model.samples.t)
    assert rows == 51
    for field in (model.samples.position, model.samples.velocity, model.samples.acceleration):
        assert len(field) == rows and all(len(row) == 3 for row in field)
    # the cubic's own closed form (rest to rest): q(t) = q0 + (q1 - q0)(3 s^2 - 2 s^3)
    for t, row in zip(model.samples.t, model.samples.position, strict=True):
        for j, q in enumerate(row):
            assert q == pytest.approx((0.5 + 0.01 * j) * (3 * t**2 - 2 * t**3), abs=1e-12)


def test_an_answer_over_the_byte_cap_is_a_413_naming_cap_and_estimate(http: httpx.Client) -> None:
    # issue 12: this 176-byte request made a 187 MB answer
    answer = http.post("/v1/trajectories", json=_cubic(16, 99999.0))
    assert answer.status_code == 413
    problem = answer.json()
    rows = math.ceil(1.0 * 99999.0) + 1  # the k / rate before the end, and the end
    estimate = (rows * (1 + 3 * 16) + 16 * 4 + 2) * BYTES_PER_NUMBER
    assert problem["type"] == "/problems/too-large"
    assert problem["limit"] == 32 * 1024 * 1024 and problem["estimate"] == estimate
    assert "max_answer_bytes" in problem["detail"] and str(estimate) in problem["detail"]
    assert problem["errors"][0]["loc"] == ["body", "sample_rate"]


def test_the_estimate_bounds_the_bytes_sent(http: httpx.Client) -> None:
    answer = http.post("/v1/trajectories", json=_cubic(16, 2000.0))
    assert answer.status_code == 200
    rows = len(answer.json()["samples"]["t"])
    assert len(answer.content) <= (rows * 49 + 66) * BYTES_PER_NUMBER


@pytest.fixture(scope="module")
def roomy(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    folder: Path = tmp_path_factory.mktemp("answers")
    with running_server(
        folder / "a.sqlite3",
        folder / "uvicorn.log",
        WAYPATH_PLANNER_WORKERS="2",
        WAYPATH_MAX_ANSWER_BYTES=str(120 * 1024 * 1024),
    ) as base:
        yield base


def test_livez_answers_while_large_answers_are_written(roomy: str) -> None:
    big = _cubic(16, 20000.0, duration=2.0)  # 40,001 samples of 16 joints: about 37 MB of JSON
    with (
        httpx.Client(base_url=roomy, timeout=120.0) as heavy,
        httpx.Client(base_url=roomy, timeout=2.0) as probe,  # the bound: a stall past it fails
        concurrent.futures.ThreadPoolExecutor(2) as executor,
    ):
        answers = [executor.submit(heavy.post, "/v1/trajectories", json=big) for _ in range(2)]
        probes = 0
        while not all(a.done() for a in answers):
            assert probe.get("/livez").status_code == 200
            probes += 1
            time.sleep(0.05)
        sizes = [len(a.result().content) for a in answers]
    assert all(a.result().status_code == 200 for a in answers)
    assert min(sizes) > 30_000_000 and probes >= 3
