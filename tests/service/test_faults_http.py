"""Fault tests through HTTP: planners that hang, exit or crash never take the service down."""

from __future__ import annotations

import concurrent.futures
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from tests._server import running_server

pytestmark = pytest.mark.http


@pytest.fixture(scope="module")
def faulty(tmp_path_factory: pytest.TempPathFactory) -> Iterator[httpx.Client]:
    folder: Path = tmp_path_factory.mktemp("faults")
    with (
        running_server(
            folder / "w.sqlite3",
            folder / "uvicorn.log",
            WAYPATH_TEST_FAULTS="true",
            WAYPATH_PLANNER_WORKERS="2",
            WAYPATH_SOLVE_TIMEOUT="5",
        ) as base,
        httpx.Client(base_url=base, timeout=30.0) as client,
    ):
        yield client


def test_a_hung_planner_is_a_timeout_and_livez_keeps_answering(faulty: httpx.Client) -> None:
    with concurrent.futures.ThreadPoolExecutor(1) as executor:
        hung = executor.submit(
            faulty.post, "/v1/_faults/sleep", params={"seconds": 60, "time_budget": 0.5}
        )
        assert faulty.get("/livez").status_code == 200
        answer = hung.result(timeout=20)
    assert answer.status_code == 422
    assert answer.headers["content-type"] == "application/problem+json"
    assert answer.json()["type"] == "/problems/solver-timeout"
    assert faulty.post("/v1/_faults/sleep", params={"seconds": 0}).status_code == 200


@pytest.mark.parametrize("kind", ["exit", "segfault"])
def test_a_dead_worker_is_a_500_naming_the_request_id(faulty: httpx.Client, kind: str) -> None:
    answer = faulty.post(f"/v1/_faults/{kind}", headers={"X-Request-ID": f"fault-{kind}"})
    assert answer.status_code == 500
    assert answer.headers["x-request-id"] == f"fault-{kind}"
    body = answer.json()
    assert body["type"] == "/problems/internal"
    assert body["request_id"] == f"fault-{kind}"
    assert f"fault-{kind}" in body["detail"]
    assert faulty.post("/v1/_faults/sleep", params={"seconds": 0}).status_code == 200


def test_readyz_is_ready_and_every_answer_has_a_request_id(faulty: httpx.Client) -> None:
    answer = faulty.get("/readyz")
    assert answer.status_code == 200 and answer.json()["status"] == "ok"
    assert len(answer.headers["x-request-id"]) == 32
    missing = faulty.get("/nowhere")
    assert missing.status_code == 404
    assert missing.json()["request_id"] == missing.headers["x-request-id"]


def test_a_client_that_goes_away_frees_its_planner(tmp_path: Path) -> None:
    env = {
        "WAYPATH_TEST_FAULTS": "true",
        "WAYPATH_PLANNER_WORKERS": "1",
        "WAYPATH_QUEUE_TIMEOUT": "3",
    }
    with running_server(tmp_path / "g.sqlite3", tmp_path / "g.log", **env) as base:
        with pytest.raises(httpx.ReadTimeout):  # the client gives up on a 60 s call
            httpx.post(f"{base}/v1/_faults/sleep", params={"seconds": 60}, json={}, timeout=1.0)
        # the only worker was freed (killed and replaced): no 503 after the queue timeout
        answer = httpx.post(f"{base}/v1/_faults/sleep", params={"seconds": 0}, timeout=30.0)
        assert answer.status_code == 200
    assert "client-gone" in (tmp_path / "g.log").read_text()
