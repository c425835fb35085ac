"""kill -9: a planner worker mid-load, and the whole service mid-store (then restarted).

Nothing acknowledged may be lost: every trajectory answered with an ``id`` and
every program point answered 201 is there after the restart, identical, and
SQLite's ``PRAGMA integrity_check`` says ``ok`` (the same data check on PostgreSQL).
"""

from __future__ import annotations

import os
import signal
import sqlite3
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests._databases import postgres_database
from tests._server import running_server, server_process

pytestmark = pytest.mark.http

CUBIC = {"method": "cubic", "waypoints": [[0.0, 1.0], [1.0, 0.0]], "times": [0.0, 1.0]}


def _descendants(pid: int) -> list[int]:
    parents: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            parents.setdefault(ppid, []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        for child in parents.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def _planner_workers(server_pid: int) -> list[int]:
    """The pool's worker processes: grandchildren of the server (through the fork server)."""
    children = set(_descendants(server_pid))
    direct = {p for p in children if _ppid(p) == server_pid}
    return [p for p in children if p not in direct]


def _ppid(pid: int) -> int:
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


def test_kill_9_of_a_worker_mid_load_answers_a_problem_and_heals(tmp_path: Path) -> None:
    env = {"WAYPATH_TEST_FAULTS": "true", "WAYPATH_PLANNER_WORKERS": "2"}
    with (
        server_process(tmp_path / "w.sqlite3", tmp_path / "w.log", **env) as (base, proc),
        httpx.Client(base_url=base, timeout=60) as client,
        ThreadPoolExecutor(2) as pool,
    ):
        slow = [
            pool.submit(client.post, "/v1/_faults/sleep", params={"seconds": 3}) for _ in range(2)
        ]
        time.sleep(1.0)
        workers = _planner_workers(proc.pid)
        assert len(workers) == 2
        for pid in workers:
            os.kill(pid, signal.SIGKILL)
        answers = [future.result(timeout=30) for future in slow]
        assert [a.status_code for a in answers] == [500, 500]
        assert all(a.json()["type"] == "/problems/internal" for a in answers)
        healed = client.post("/v1/_faults/sleep", params={"seconds": 0})
        assert healed.status_code == 200
        assert client.get("/readyz").status_code == 200


def _load_until_killed(
    base: str, proc: Any, program_id: str
) -> tuple[dict[str, dict[str, Any]], dict[int, float]]:
    stored: dict[str, dict[str, Any]] = {}
    points: dict[int, float] = {}
    stop = threading.Event()

    def store() -> None:
        with httpx.Client(base_url=base, timeout=10) as client:
            while not stop.is_set():
                try:
                    answer = client.post("/v1/trajectories?store=true", json=CUBIC)
                except httpx.HTTPError:
                    return
                if answer.status_code == 200:
                    stored[answer.json()["id"]] = answer.json()

    def teach(worker: int) -> None:
        with httpx.Client(base_url=base, timeout=10) as client:
            k = 0
            while not stop.is_set():
                value = worker * 1e6 + k
                k += 1
                try:
                    answer = client.post(
                        f"/v1/programs/{program_id}/points", json={"positions": [value]}
                    )
                except httpx.HTTPError:
                    return
                if answer.status_code == 201:
                    points[int(answer.json()["index"])] = value

    threads = [threading.Thread(target=store) for _ in range(2)]
    threads += [threading.Thread(target=teach, args=(w,)) for w in range(2)]
    for thread in threads:
        thread.start()
    time.sleep(1.5)
    proc.kill()  # SIGKILL, no shutdown
    proc.wait()
    stop.set()
    for thread in threads:
        thread.join(timeout=30)
    return stored, points


@contextmanager
def _database(kind: str, folder: Path) -> Iterator[dict[str, str]]:
    if kind == "sqlite":
        yield {}
        return
    with postgres_database() as url:
        yield {"WAYPATH_DATABASE_URL": url}


@pytest.mark.parametrize("kind", ["sqlite", "postgresql"])
def test_kill_9_mid_store_loses_nothing_acknowledged(tmp_path: Path, kind: str) -> None:
    db = tmp_path / "k.sqlite3"
    with _database(kind, tmp_path) as env:
        env = {**env, "WAYPATH_PLANNER_WORKERS": "1"}
        with server_process(db, tmp_path / "k.log", **env) as (base, proc):
            created = httpx.post(f"{base}/v1/programs", json={"name": "k", "dof": 1}, timeout=30)
            program_id = created.json()["id"]
            stored, points = _load_until_killed(base, proc, program_id)
        assert stored and points
        if kind == "sqlite":
            with sqlite3.connect(db) as conn:
                assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        with (
            running_server(db, tmp_path / "k2.log", **env) as base,
            httpx.Client(base_url=base, timeout=30) as client,
        ):
            for trajectory_id, body in stored.items():
                assert client.get(f"/v1/trajectories/{trajectory_id}").json() == body
            program = client.get(f"/v1/programs/{program_id}").json()
            kept = {p["index"]: p["positions"][0] for p in program["points"]}
            assert [p["index"] for p in program["points"]] == list(range(len(kept)))
            for index, value in points.items():
                assert kept[index] == value
