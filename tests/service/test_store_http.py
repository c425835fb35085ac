"""Stores over HTTP: idempotency keys, DELETE, quotas; two service processes on one PostgreSQL."""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import httpx
import pytest

from tests._databases import postgres_database
from tests._server import running_server

pytestmark = pytest.mark.http

CUBIC = {"method": "cubic", "waypoints": [[0.0], [1.0]], "times": [0.0, 1.0]}


def _store(client: httpx.Client, **headers: str) -> httpx.Response:
    return client.post("/v1/trajectories", params={"store": "true"}, json=CUBIC, headers=headers)


def test_idempotency_key_and_delete(http: httpx.Client) -> None:
    first = _store(http, **{"Idempotency-Key": "retry-me-1"})
    again = _store(http, **{"Idempotency-Key": "retry-me-1"})
    assert first.status_code == again.status_code == 200
    assert first.json()["id"] == again.json()["id"]
    other = _store(http).json()["id"]
    assert other != first.json()["id"]
    assert http.delete(f"/v1/trajectories/{other}").status_code == 204
    assert http.get(f"/v1/trajectories/{other}").status_code == 404
    gone = http.delete(f"/v1/trajectories/{other}")
    assert gone.status_code == 404 and gone.json()["type"] == "/problems/not-found"


def test_quota_and_answer_size_are_413(tmp_path: Path) -> None:
    with (
        running_server(
            tmp_path / "q.sqlite3",
            tmp_path / "q.log",
            WAYPATH_MAX_STORED_TRAJECTORIES="2",
            WAYPATH_MAX_STORED_ANSWER_BYTES="20000",
            WAYPATH_PLANNER_WORKERS="1",
        ) as base,
        httpx.Client(base_url=base, timeout=60) as client,
    ):
        assert _store(client).status_code == 200
        assert _store(client).status_code == 200
        full = _store(client)
        assert full.status_code == 413
        assert "max_stored_trajectories" in full.json()["detail"]
        big = client.post(
            "/v1/trajectories", params={"store": "true"}, json={**CUBIC, "sample_rate": 500}
        )
        assert big.status_code == 413
        assert big.json()["limit"] == 20000


@pytest.fixture(scope="module")
def two_replicas(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    folder = tmp_path_factory.mktemp("replicas")
    with postgres_database() as url:
        settings = {"WAYPATH_DATABASE_URL": url, "WAYPATH_PLANNER_WORKERS": "1"}
        with (
            running_server(folder / "a", folder / "a.log", **settings) as a,
            running_server(folder / "b", folder / "b.log", **settings) as b,
        ):
            yield a, b


def test_stored_through_one_replica_read_through_the_other(two_replicas: tuple[str, str]) -> None:
    a, b = two_replicas
    with httpx.Client(base_url=a, timeout=60) as ca, httpx.Client(base_url=b, timeout=60) as cb:
        stored = _store(ca).json()
        assert cb.get(f"/v1/trajectories/{stored['id']}").json() == stored
        assert cb.get(f"/v1/trajectories/{stored['id']}/table", params={"rate": 10}).is_success


def test_a_program_taught_through_both_replicas_at_once(two_replicas: tuple[str, str]) -> None:
    a, b = two_replicas
    with httpx.Client(base_url=a, timeout=60) as ca, httpx.Client(base_url=b, timeout=60) as cb:
        program = ca.post("/v1/programs", json={"name": "both", "dof": 1}).json()

        def teach(k: int) -> int:
            client = ca if k % 2 else cb
            answer = client.post(f"/v1/programs/{program['id']}/points", json={"positions": [k]})
            assert answer.status_code == 201, answer.text
            return int(answer.json()["index"])

        with ThreadPoolExecutor(max_workers=8) as executor:
            indexes = list(executor.map(teach, range(60)))
        assert sorted(indexes) == list(range(60))
        points = cb.get(f"/v1/programs/{program['id']}").json()["points"]
        assert [p["index"] for p in points] == list(range(60))
        by_index = {i: k for k, i in enumerate(indexes)}
        assert [p["positions"][0] for p in points] == [by_index[i] for i in range(60)]
