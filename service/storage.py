"""Durable storage of trajectories and taught programs (SQLite, standard library).

One :class:`Storage` per application, opened on start-up from
``settings.database_url`` (``sqlite:///PATH``). The database runs in WAL mode,
so readers never wait for a writer; every call takes a lock around the one
connection, which makes the object safe to share between the worker threads
that serve concurrent requests. Each write is committed before the call
returns, so nothing acknowledged is lost when the process stops.

A stored trajectory keeps the full answer (the JSON the client received) and,
in their own columns, the breakpoints and coefficients, so tables and streams
re-evaluate the motion without reading back a large answer with samples.
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "ProgramPointRecord",
    "ProgramRecord",
    "Storage",
    "StoredMotion",
    "TrajectoryRecord",
    "sqlite_path",
]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS trajectories (
    id           TEXT PRIMARY KEY,
    created_at   REAL NOT NULL,
    dof          INTEGER NOT NULL,
    breakpoints  TEXT NOT NULL,
    coefficients TEXT NOT NULL,
    body         TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS programs (
    id         TEXT PRIMARY KEY,
    created_at REAL NOT NULL,
    name       TEXT NOT NULL,
    dof        INTEGER NOT NULL,
    speed      REAL,
    limits     TEXT
);
CREATE TABLE IF NOT EXISTS program_points (
    program_id TEXT NOT NULL REFERENCES programs(id) ON DELETE CASCADE,
    position   INTEGER NOT NULL,
    joints     TEXT NOT NULL,
    speed      REAL,
    PRIMARY KEY (program_id, position)
);
CREATE TABLE IF NOT EXISTS navigation_sessions (
    id         TEXT PRIMARY KEY,
    updated_at REAL NOT NULL,
    state      BLOB NOT NULL
);
"""


def sqlite_path(database_url: str) -> str:
    """The file path of a ``sqlite:///PATH`` URL (``sqlite:////abs/path`` for absolute ones)."""
    prefix = "sqlite:///"
    if not database_url.startswith(prefix) or len(database_url) == len(prefix):
        raise ValueError(
            f"database_url = {database_url!r} is not supported; use sqlite:///PATH "
            "(WAYPATH_DATABASE_URL)"
        )
    return database_url[len(prefix) :]


@dataclass(frozen=True)
class StoredMotion:
    """What tables and streams need of a stored trajectory."""

    id: str
    dof: int
    breakpoints: list[float]
    coefficients: list[list[list[float]]]


@dataclass(frozen=True)
class TrajectoryRecord:
    """One line of the list of stored trajectories."""

    id: str
    created_at: float
    dof: int
    method: str
    duration: float


@dataclass(frozen=True)
class ProgramPointRecord:
    """One taught point: joint positions [rad or m] and an optional speed [rad/s or m/s]."""

    index: int
    joints: list[float]
    speed: float | None


@dataclass(frozen=True)
class ProgramRecord:
    """A taught program and its points, in teaching order."""

    id: str
    created_at: float
    name: str
    dof: int
    speed: float | None
    limits: dict[str, Any] | None
    points: list[ProgramPointRecord]


class Storage:
    """Trajectories and programs in one SQLite file; safe to share between threads."""

    def __init__(self, database_url: str) -> None:
        path = sqlite_path(database_url)
        if path != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        self._lock = threading.Lock()
        self._conn = sqlite3.connect(path, check_same_thread=False, isolation_level=None)
        with self._locked() as conn:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=NORMAL")
            conn.execute("PRAGMA foreign_keys=ON")
            conn.execute("PRAGMA busy_timeout=5000")
            conn.executescript(_SCHEMA)

    @contextmanager
    def _locked(self) -> Iterator[sqlite3.Connection]:
        with self._lock:
            yield self._conn

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        with self._locked() as conn:
            conn.execute("BEGIN IMMEDIATE")
            try:
                yield conn
            except BaseException:
                conn.execute("ROLLBACK")
                raise
            conn.execute("COMMIT")

    def close(self) -> None:
        """Close the connection (the data stays in the file)."""
        with self._locked() as conn:
            conn.close()

    # -- trajectories -------------------------------------------------------

    def save_trajectory(self, body: dict[str, Any]) -> str:
        """Store an answer (a trajectory body as JSON-ready dict); return its new id."""
        new_id = uuid.uuid4().hex
        stored = dict(body, id=new_id)
        with self._transaction() as conn:
            conn.execute(
                "INSERT INTO trajectories (id, created_at, dof, breakpoints, coefficients, body) "
                "VALUES (?, ?, ?, ?, ?, ?)",
                (
                    new_id,
                    time.time(),
                    int(body["dof"]),
                    json.dumps(body["breakpoints"]),
                    json.dumps(body["coefficients"]),
                    json.dumps(stored, allow_nan=False, separators=(",", ":")),
                ),
            )
        return new_id

    def trajectory_body(self, trajectory_id: str) -> str | None:
        """The stored answer as JSON text, or None if there is no such id."""
        with self._locked() as conn:
            row = conn.execute(
                "SELECT body FROM trajectories WHERE id = ?", (trajectory_id,)
            ).fetchone()
        return None if row is None else str(row[0])

    def trajectory_motion(self, trajectory_id: str) -> StoredMotion | None:
        """Breakpoints and coefficients of a stored trajectory, or None."""
        with self._locked() as conn:
            row = conn.execute(
                "SELECT dof, breakpoints, coefficients FROM trajectories WHERE id = ?",
                (trajectory_id,),
            ).fetchone()
        if row is None:
            return None
        return StoredMotion(trajectory_id, int(row[0]), json.loads(row[1]), json.loads(row[2]))

    def trajectories(self, limit: int, offset: int) -> tuple[int, list[TrajectoryRecord]]:
        """The total count and one page of stored trajectories (newest first, bodies omitted)."""
        with self._locked() as conn:
            total = int(conn.execute("SELECT COUNT(*) FROM trajectories").fetchone()[0])
            rows = conn.execute(
                "SELECT id, created_at, dof, json_extract(body, '$.method'), "
                "json_extract(body, '$.duration') FROM trajectories "
                "ORDER BY created_at DESC, id LIMIT ? OFFSET ?",
                (limit, offset),
            ).fetchall()
        return total, [
            TrajectoryRecord(str(r[0]), float(r[1]), int(r[2]), str(r[3]), float(r[4]))
            for r in rows
        ]

    def link_retarget(self, old_id: str, new_id: str, at: float) -> str | None:
        """Record in ``old_id``'s stored answer that it was retargeted to ``new_id`` at ``at``.

        Adds ``"retargeted_to": {"id", "at"}`` to the stored body (so ``GET`` shows
        it). Returns None when linked, else the id it was already retargeted to
        (a trajectory is retargeted once; retarget the newest one). Atomic.
        """
        with self._transaction() as conn:
            row = conn.execute("SELECT body FROM trajectories WHERE id = ?", (old_id,)).fetchone()
            body = json.loads(row[0])
            existing = body.get("retargeted_to")
            if existing is not None:
                return str(existing["id"])
            body["retargeted_to"] = {"id": new_id, "at": at}
            conn.execute(
                "UPDATE trajectories SET body = ? WHERE id = ?",
                (json.dumps(body, allow_nan=False, separators=(",", ":")), old_id),
            )
        return None

    # -- programs -----------------------------------------------------------

    def create_program(
        self, name: str, dof: int, speed: float | None, limits: dict[str, Any] | None
    ) -> ProgramRecord:
        """Create an empty program and return it."""
        record = ProgramRecord(uuid.uuid4().hex, time.time(), name, dof, speed, limits, [])
        with self._transaction() as conn:
            conn.execute(
                "INSERT INTO programs (id, created_at, name, dof, speed, limits) "
                "VALUES (?, ?, ?, ?, ?, ?)",
                (
                    record.id,
                    record.created_at,
                    name,
                    dof,
                    speed,
                    None if limits is None else json.dumps(limits),
                ),
            )
        return record

    def program(self, program_id: str) -> ProgramRecord | None:
        """A program with its points, or None."""
        with self._locked() as conn:
            row = conn.execute(
                "SELECT id, created_at, name, dof, speed, limits FROM programs WHERE id = ?",
                (program_id,),
            ).fetchone()
            if row is None:
                return None
            points = conn.execute(
                "SELECT position, joints, speed FROM program_points "
                "WHERE program_id = ? ORDER BY position",
                (program_id,),
            ).fetchall()
        return _program(row, points)

    def programs(self, limit: int, offset: int) -> tuple[int, list[ProgramRecord]]:
        """The total count and one page of programs (oldest first, points omitted)."""
        with self._locked() as conn:
            total = int(conn.execute("SELECT COUNT(*) FROM programs").fetchone()[0])
            rows = conn.execute(
                "SELECT id, created_at, name, dof, speed, limits FROM programs "
                "ORDER BY created_at, id LIMIT ? OFFSET ?",
                (limit, offset),
            ).fetchall()
        return total, [_program(row, []) for row in rows]

    def add_point(
        self, program_id: str, joints: list[float], speed: float | None, max_points: int
    ) -> ProgramPointRecord | None:
        """Append a point; None if the program is gone.

        Raises :class:`OverflowError` when the program already holds ``max_points``.
        """
        with self._transaction() as conn:
            found = conn.execute("SELECT 1 FROM programs WHERE id = ?", (program_id,))
            if found.fetchone() is None:
                return None
            count = int(
                conn.execute(
                    "SELECT COUNT(*) FROM program_points WHERE program_id = ?", (program_id,)
                ).fetchone()[0]
            )
            if count >= max_points:
                raise OverflowError(count)
            conn.execute(
                "INSERT INTO program_points (program_id, position, joints, speed) "
                "VALUES (?, ?, ?, ?)",
                (program_id, count, json.dumps(joints), speed),
            )
        return ProgramPointRecord(count, joints, speed)

    def delete_program(self, program_id: str) -> bool:
        """Delete a program and its points; False if there was none."""
        with self._transaction() as conn:
            cursor = conn.execute("DELETE FROM programs WHERE id = ?", (program_id,))
        return cursor.rowcount > 0

    # -- navigation sessions (branch nav: one table, these five methods) ----

    def put_navigation(self, session_id: str, blob: bytes, now: float) -> None:
        """Insert or replace a navigation session's state (an opaque blob) used at ``now``."""
        with self._transaction() as conn:
            conn.execute(
                "INSERT OR REPLACE INTO navigation_sessions (id, updated_at, state) "
                "VALUES (?, ?, ?)",
                (session_id, now, blob),
            )

    def get_navigation(self, session_id: str) -> tuple[bytes, float] | None:
        """A session's blob and last use [s since the epoch], or None."""
        with self._locked() as conn:
            row = conn.execute(
                "SELECT state, updated_at FROM navigation_sessions WHERE id = ?", (session_id,)
            ).fetchone()
        return None if row is None else (bytes(row[0]), float(row[1]))

    def delete_navigation(self, session_id: str) -> bool:
        """Delete a session; False if there was none."""
        with self._transaction() as conn:
            cursor = conn.execute("DELETE FROM navigation_sessions WHERE id = ?", (session_id,))
        return cursor.rowcount > 0

    def expire_navigation(self, older_than: float) -> int:
        """Delete the sessions last used before ``older_than``; return how many."""
        with self._transaction() as conn:
            cursor = conn.execute(
                "DELETE FROM navigation_sessions WHERE updated_at < ?", (older_than,)
            )
        return int(cursor.rowcount)

    def count_navigation(self) -> int:
        """How many sessions are stored."""
        with self._locked() as conn:
            return int(conn.execute("SELECT COUNT(*) FROM navigation_sessions").fetchone()[0])


def _program(row: tuple[Any, ...], points: list[tuple[Any, ...]]) -> ProgramRecord:
    return ProgramRecord(
        id=str(row[0]),
        created_at=float(row[1]),
        name=str(row[2]),
        dof=int(row[3]),
        speed=None if row[4] is None else float(row[4]),
        limits=None if row[5] is None else json.loads(row[5]),
        points=[
            ProgramPointRecord(int(p[0]), json.loads(p[1]), None if p[2] is None else float(p[2]))
            for p in points
        ],
    )
