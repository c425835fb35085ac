"""The SQLite storage on its own: durability, WAL, threads, cascades."""

from __future__ import annotations

import json
import sqlite3
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from service.storage import Storage, sqlite_path


def _body(k: int) -> dict[str, Any]:
    return {
        "method": "cubic",
        "dof": 1,
        "duration": 1.0,
        "breakpoints": [0.0, 1.0],
        "coefficients": [[[float(k), 0.0, 3.0, -2.0]]],
        "id": None,
    }


def test_sqlite_urls() -> None:
    assert sqlite_path("sqlite:///waypath.sqlite3") == "waypath.sqlite3"
    assert sqlite_path("sqlite:////data/waypath.sqlite3") == "/data/waypath.sqlite3"
    for bad in ("postgresql://db/x", "sqlite://", "sqlite:///", "waypath.sqlite3"):
        with pytest.raises(ValueError, match="database_url"):
            sqlite_path(bad)


def test_the_database_is_in_wal_mode_and_survives_reopening(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path}/sub/dir/w.sqlite3"
    storage = Storage(url)
    new_id = storage.save_trajectory(_body(7))
    storage.close()
    with sqlite3.connect(tmp_path / "sub" / "dir" / "w.sqlite3") as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    again = Storage(url)
    motion = again.trajectory_motion(new_id)
    assert motion is not None
    assert motion.coefficients == [[[7.0, 0.0, 3.0, -2.0]]]
    assert motion.breakpoints == [0.0, 1.0]
    body = again.trajectory_body(new_id)
    assert body is not None
    assert json.loads(body) == {**_body(7), "id": new_id}
    assert again.trajectory_body("missing") is None
    again.close()


def test_concurrent_writers_and_readers(tmp_path: Path) -> None:
    storage = Storage(f"sqlite:///{tmp_path}/c.sqlite3")

    def save_and_read(k: int) -> tuple[int, float]:
        new_id = storage.save_trajectory(_body(k))
        motion = storage.trajectory_motion(new_id)
        assert motion is not None
        return k, motion.coefficients[0][0][0]

    with ThreadPoolExecutor(max_workers=8) as executor:
        results = list(executor.map(save_and_read, range(200)))
    assert results == [(k, float(k)) for k in range(200)]
    storage.close()


def test_program_points_in_order_cap_and_cascade(tmp_path: Path) -> None:
    storage = Storage(f"sqlite:///{tmp_path}/p.sqlite3")
    program = storage.create_program("weld", 2, 0.5, {"velocity": [1.0, 1.0]})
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
    assert storage.programs(10, 0)[0] == 1
    assert storage.delete_program(program.id) is True
    assert storage.delete_program(program.id) is False
    assert storage.program(program.id) is None
    assert storage.add_point(program.id, [0.0, 0.0], None, max_points=3) is None
    leftover = storage._conn.execute("SELECT COUNT(*) FROM program_points").fetchone()[0]
    assert leftover == 0
    storage.close()
