"""The storage on its own, on SQLite and on PostgreSQL: durability, threads, order, cascades."""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest
from sqlalchemy import create_engine, inspect

from service.db import current_revision, make_engine, sqlite_path
from service.storage import Storage
from tests._databases import fresh_database


def _body(k: int) -> dict[str, Any]:
    return {
        "method": "cubic",
        "dof": 1,
        "duration": 1.0,
        "breakpoints": [0.0, 1.0],
        "coefficients": [[[float(k), 0.0, 3.0, -2.0]]],
        "id": None,
    }


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    with fresh_database(request.param, str(tmp_path)) as url:
        yield url


@pytest.fixture
def storage(database_url: str) -> Iterator[Storage]:
    opened = Storage(database_url)
    yield opened
    opened.close()


def test_sqlite_urls() -> None:
    assert sqlite_path("sqlite:///waypath.sqlite3") == "waypath.sqlite3"
    assert sqlite_path("sqlite:////data/waypath.sqlite3") == "/data/waypath.sqlite3"
    for bad in ("postgresql://db/x", "sqlite://", "sqlite:///", "waypath.sqlite3"):
        with pytest.raises(ValueError, match="database_url"):
            sqlite_path(bad)
    with pytest.raises(ValueError, match="not supported"):
        make_engine("mysql://db/x")


def test_migrations_reach_head_and_match_the_tables(database_url: str) -> None:
    storage = Storage(database_url)
    engine = make_engine(database_url)
    assert current_revision(engine) == "0004"
    names = set(inspect(engine).get_table_names())
    assert {"trajectories", "programs", "program_points", "navigation_sessions"} <= names
    columns = {c["name"] for c in inspect(engine).get_columns("trajectories")}
    assert {"owner", "size_bytes", "idempotency_key"} <= columns
    assert "dwell" in {c["name"] for c in inspect(engine).get_columns("program_points")}
    Storage(database_url).close()  # a second start finds the schema up to date
    engine.dispose()
    storage.close()


def test_a_database_from_before_the_migrations_is_upgraded(tmp_path: Path) -> None:
    path = tmp_path / "old.sqlite3"
    with sqlite3.connect(path) as conn:  # the schema the standard-library storage made
        conn.executescript(
            "CREATE TABLE trajectories (id TEXT PRIMARY KEY, created_at REAL NOT NULL, "
            "dof INTEGER NOT NULL, breakpoints TEXT NOT NULL, coefficients TEXT NOT NULL, "
            "body TEXT NOT NULL);"
            "INSERT INTO trajectories VALUES ('old', 1.0, 1, '[0,1]', '[[[1,0,0,0]]]', '{}');"
            "CREATE TABLE programs (id TEXT PRIMARY KEY, created_at REAL NOT NULL, "
            "name TEXT NOT NULL, dof INTEGER NOT NULL, speed REAL, limits TEXT);"
            "CREATE TABLE program_points (program_id TEXT NOT NULL REFERENCES programs(id) "
            "ON DELETE CASCADE, position INTEGER NOT NULL, joints TEXT NOT NULL, speed REAL, "
            "PRIMARY KEY (program_id, position));"
        )
    storage = Storage(f"sqlite:///{path}")
    assert storage.trajectory_body("old") == "{}"
    assert storage.trajectory_owner("old") == (True, None)
    storage.close()


def test_stored_answers_survive_reopening(database_url: str) -> None:
    storage = Storage(database_url)
    new_id = storage.save_trajectory(_body(7))
    storage.close()
    again = Storage(database_url)
    motion = again.trajectory_motion(new_id)
    assert motion is not None
    assert motion.coefficients == [[[7.0, 0.0, 3.0, -2.0]]]
    assert motion.breakpoints == [0.0, 1.0]
    body = again.trajectory_body(new_id)
    assert body is not None
    assert json.loads(body) == {**_body(7), "id": new_id}
    assert again.trajectory_body("missing") is None
    assert len(new_id) == 32 and int(new_id, 16) >= 0
    again.close()


def test_the_sqlite_database_is_in_wal_mode(tmp_path: Path) -> None:
    Storage(f"sqlite:///{tmp_path}/sub/dir/w.sqlite3").close()
    with sqlite3.connect(tmp_path / "sub" / "dir" / "w.sqlite3") as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"


def test_concurrent_writers_and_readers(storage: Storage) -> None:
    def save_and_read(k: int) -> tuple[int, float]:
        new_id = storage.save_trajectory(_body(k))
        motion = storage.trajectory_motion(new_id)
        assert motion is not None
        return k, motion.coefficients[0][0][0]

    with ThreadPoolExecutor(max_workers=8) as executor:
        results = list(executor.map(save_and_read, range(100)))
    assert results == [(k, float(k)) for k in range(100)]
    assert storage.trajectory_count() == 100


def test_idempotency_keys_owner_delete_and_expiry(storage: Storage) -> None:
    first = storage.save_trajectory(_body(1), owner="cell-1", idempotency_key="k-1")
    assert storage.save_trajectory(_body(2), idempotency_key="k-1") == first
    assert storage.trajectory_count() == 1
    assert storage.trajectory_owner(first) == (True, "cell-1")
    assert storage.delete_trajectory(first) is True
    assert storage.delete_trajectory(first) is False
    assert storage.trajectory_owner(first) == (False, None)
    storage.save_trajectory(_body(3))
    assert storage.expire_trajectories(older_than=0.0) == 0
    assert storage.expire_trajectories(older_than=4e9) == 1
    assert storage.trajectory_count() == 0


def test_program_points_in_order_cap_and_cascade(storage: Storage, database_url: str) -> None:
    program = storage.create_program("weld", 2, 0.5, {"velocity": [1.0, 1.0]}, owner="cell-1")
    for k in range(3):
        point = storage.add_point(program.id, [k, -k], None if k else 2.0, max_points=3)
        assert point is not None and point.index == k
    with pytest.raises(OverflowError):
        storage.add_point(program.id, [9.0, 9.0], None, max_points=3)
    stored = storage.program(program.id)
    assert stored is not None
    assert [p.joints for p in stored.points] == [[0, 0], [1, -1], [2, -2]]
    assert [p.speed for p in stored.points] == [2.0, None, None]
    assert stored.limits == {"velocity": [1.0, 1.0]}
    assert stored.owner == "cell-1"
    assert storage.programs(10, 0)[0] == 1
    assert storage.delete_program(program.id) is True
    assert storage.delete_program(program.id) is False
    assert storage.program(program.id) is None
    assert storage.add_point(program.id, [0.0, 0.0], None, max_points=3) is None
    engine = create_engine(database_url)
    with engine.connect() as conn:
        assert conn.exec_driver_sql("SELECT COUNT(*) FROM program_points").scalar_one() == 0
    engine.dispose()


def test_points_added_from_many_threads_lose_none_and_keep_order(storage: Storage) -> None:
    program = storage.create_program("busy", 1, None, None)
    with ThreadPoolExecutor(max_workers=8) as executor:
        added = list(
            executor.map(lambda k: storage.add_point(program.id, [k], None, 1000), range(80))
        )
    assert sorted(p.index for p in added if p is not None) == list(range(80))
    stored = storage.program(program.id)
    assert stored is not None
    assert [p.index for p in stored.points] == list(range(80))
    assert sorted(p.joints[0] for p in stored.points) == list(range(80))


def test_navigation_sessions(storage: Storage) -> None:
    storage.put_navigation("s1", b"\x00state-1", 100.0)
    assert storage.get_navigation("s1") == (b"\x00state-1", 100.0)
    storage.put_navigation("s1", b"state-2", 200.0)  # replaced, not duplicated
    assert storage.get_navigation("s1") == (b"state-2", 200.0)
    assert storage.count_navigation() == 1
    assert storage.expire_navigation(older_than=150.0) == 0
    assert storage.expire_navigation(older_than=250.0) == 1
    assert storage.get_navigation("s1") is None
    storage.put_navigation("s2", b"x", 1.0)
    assert storage.delete_navigation("s2") is True
    assert storage.delete_navigation("s2") is False
    assert storage.get_navigation("missing") is None and storage.count_navigation() == 0
