"""Durable storage of trajectories, taught programs and navigation sessions (SQLAlchemy 2).

One :class:`Storage` per application, opened on start-up from
``settings.database_url``: SQLite (the embedded default, WAL mode, each commit
synced) or PostgreSQL, where several service processes share one database.
Opening it applies the migrations (:func:`service.db.upgrade`). Every write
is committed before the call returns, so nothing acknowledged is lost when a
process stops. Ids are 128-bit random (``uuid4``), never guessable.

Programs edited through several processes at once keep every point, in
order: adding a point locks the program's row (``SELECT ... FOR UPDATE`` on
PostgreSQL; on SQLite every write transaction starts ``BEGIN IMMEDIATE``),
so points are numbered one after another.

A stored trajectory keeps the full answer (the JSON the client received) and,
in their own columns, the breakpoints and coefficients, so tables and streams
re-evaluate the motion without reading back a large answer with samples.
"""

from __future__ import annotations

import json
import time
import uuid
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from sqlalchemy import Connection, delete, func, insert, select, update
from sqlalchemy.exc import IntegrityError

from service.db import make_engine, sqlite_path, upgrade
from service.tables import navigation_sessions, program_points, programs, trajectories

__all__ = [
    "ProgramPointRecord",
    "ProgramRecord",
    "Storage",
    "StoredMotion",
    "TrajectoryRecord",
    "sqlite_path",
]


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
    """One taught point: joint positions [rad or m], an optional speed [rad/s or m/s].

    ``dwell`` [s]: where the point repeats the one before it, how long the robot
    waits there (None: the replay's ``dwell``).
    """

    index: int
    joints: list[float]
    speed: float | None
    dwell: float | None = None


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
    owner: str | None = None


def _new_id() -> str:
    return uuid.uuid4().hex


class Storage:
    """Trajectories, programs and navigation sessions; safe to share between threads."""

    def __init__(self, database_url: str, *, migrate: bool = True) -> None:
        self._engine = make_engine(database_url)
        self._sqlite = self._engine.dialect.name == "sqlite"
        if migrate:
            upgrade(self._engine)

    @property
    def dialect(self) -> str:
        """``sqlite`` or ``postgresql``."""
        return str(self._engine.dialect.name)

    @contextmanager
    def _write(self) -> Iterator[Connection]:
        """One write transaction (SQLite: ``BEGIN IMMEDIATE``, the write lock at once)."""
        with self._engine.connect() as conn:
            if not self._sqlite:
                with conn.begin():
                    yield conn
                return
            conn.exec_driver_sql("BEGIN IMMEDIATE")
            try:
                yield conn
            except BaseException:
                conn.exec_driver_sql("ROLLBACK")
                raise
            conn.exec_driver_sql("COMMIT")

    @contextmanager
    def _read(self) -> Iterator[Connection]:
        with self._engine.connect() as conn:
            yield conn

    def close(self) -> None:
        """Close every connection (the data stays in the database)."""
        self._engine.dispose()

    # -- trajectories -------------------------------------------------------

    def save_trajectory(
        self,
        body: dict[str, Any],
        *,
        owner: str | None = None,
        idempotency_key: str | None = None,
    ) -> str:
        """Store an answer (a trajectory body as JSON-ready dict); return its new id.

        With an ``idempotency_key`` that was stored before, nothing is stored and
        the earlier id is returned (a client's retry makes no duplicate).
        """
        if idempotency_key is not None:
            earlier = self.trajectory_for_key(idempotency_key)
            if earlier is not None:
                return earlier
        new_id = _new_id()
        text = json.dumps(dict(body, id=new_id), allow_nan=False, separators=(",", ":"))
        row = {
            "id": new_id,
            "created_at": time.time(),
            "dof": int(body["dof"]),
            "breakpoints": json.dumps(body["breakpoints"]),
            "coefficients": json.dumps(body["coefficients"]),
            "body": text,
            "owner": owner,
            "size_bytes": len(text),
            "idempotency_key": idempotency_key,
        }
        try:
            with self._write() as conn:
                conn.execute(insert(trajectories), row)
        except IntegrityError:
            earlier = None if idempotency_key is None else self.trajectory_for_key(idempotency_key)
            if earlier is None:
                raise
            return earlier  # the same key stored at the same moment by another process
        return new_id

    def trajectory_for_key(self, idempotency_key: str) -> str | None:
        """The id stored under an ``Idempotency-Key``, or None."""
        query = select(trajectories.c.id).where(trajectories.c.idempotency_key == idempotency_key)
        with self._read() as conn:
            found = conn.execute(query).scalar_one_or_none()
        return None if found is None else str(found)

    def trajectory_body(self, trajectory_id: str) -> str | None:
        """The stored answer as JSON text, or None if there is no such id."""
        query = select(trajectories.c.body).where(trajectories.c.id == trajectory_id)
        with self._read() as conn:
            found = conn.execute(query).scalar_one_or_none()
        return None if found is None else str(found)

    def trajectory_owner(self, trajectory_id: str) -> tuple[bool, str | None]:
        """Whether the trajectory exists, and who stored it (None: stored without a key)."""
        query = select(trajectories.c.owner).where(trajectories.c.id == trajectory_id)
        with self._read() as conn:
            row = conn.execute(query).first()
        return (False, None) if row is None else (True, row[0])

    def trajectory_motion(self, trajectory_id: str) -> StoredMotion | None:
        """Breakpoints and coefficients of a stored trajectory, or None."""
        columns = (trajectories.c.dof, trajectories.c.breakpoints, trajectories.c.coefficients)
        query = select(*columns).where(trajectories.c.id == trajectory_id)
        with self._read() as conn:
            row = conn.execute(query).first()
        if row is None:
            return None
        return StoredMotion(trajectory_id, int(row[0]), json.loads(row[1]), json.loads(row[2]))

    def delete_trajectory(self, trajectory_id: str) -> bool:
        """Delete a stored trajectory; False if there was none."""
        with self._write() as conn:
            result = conn.execute(delete(trajectories).where(trajectories.c.id == trajectory_id))
        return result.rowcount > 0

    def trajectory_count(self) -> int:
        """How many trajectories are stored."""
        with self._read() as conn:
            return int(conn.execute(select(func.count()).select_from(trajectories)).scalar_one())

    def expire_trajectories(self, older_than: float) -> int:
        """Delete the trajectories stored before ``older_than`` (Unix time [s]); return how many."""
        query = delete(trajectories).where(trajectories.c.created_at < older_than)
        with self._write() as conn:
            return int(conn.execute(query).rowcount)

    def trajectories(self, limit: int, offset: int) -> tuple[int, list[TrajectoryRecord]]:
        """The total count and one page of stored trajectories (newest first).

        The method and duration are read from each stored answer of the page
        (at most ``limit`` of them), so any database serves the list.
        """
        columns = (
            trajectories.c.id,
            trajectories.c.created_at,
            trajectories.c.dof,
            trajectories.c.body,
        )
        page = (
            select(*columns)
            .order_by(trajectories.c.created_at.desc(), trajectories.c.id)
            .limit(limit)
            .offset(offset)
        )
        with self._read() as conn:
            total = int(conn.execute(select(func.count()).select_from(trajectories)).scalar_one())
            rows = conn.execute(page).all()
        records = []
        for row in rows:
            body = json.loads(row[3])
            records.append(
                TrajectoryRecord(
                    str(row[0]),
                    float(row[1]),
                    int(row[2]),
                    str(body.get("method", "")),
                    float(body.get("duration", 0.0)),
                )
            )
        return total, records

    def link_retarget(self, old_id: str, new_id: str, at: float) -> str | None:
        """Record in ``old_id``'s stored answer that it was retargeted to ``new_id`` at ``at``.

        Adds ``"retargeted_to": {"id", "at"}`` to the stored body (so ``GET`` shows
        it). Returns None when linked, else the id it was already retargeted to
        (a trajectory is retargeted once; retarget the newest one). Atomic: the
        row is locked (``FOR UPDATE`` on PostgreSQL, the write lock on SQLite).
        """
        query = select(trajectories.c.body).where(trajectories.c.id == old_id)
        if not self._sqlite:
            query = query.with_for_update()
        with self._write() as conn:
            body = json.loads(conn.execute(query).scalar_one())
            existing = body.get("retargeted_to")
            if existing is not None:
                return str(existing["id"])
            body["retargeted_to"] = {"id": new_id, "at": at}
            text = json.dumps(body, allow_nan=False, separators=(",", ":"))
            conn.execute(
                update(trajectories)
                .where(trajectories.c.id == old_id)
                .values(body=text, size_bytes=len(text))
            )
        return None

    # -- programs -----------------------------------------------------------

    def create_program(
        self,
        name: str,
        dof: int,
        speed: float | None,
        limits: dict[str, Any] | None,
        *,
        owner: str | None = None,
        idempotency_key: str | None = None,
    ) -> ProgramRecord:
        """Create an empty program and return it.

        With an ``idempotency_key`` that was used before, nothing is created and
        the earlier program is returned as it is now (a client's retry is safe).
        """
        if idempotency_key is not None:
            earlier = self._program_for_key(idempotency_key)
            if earlier is not None:
                return earlier
        record = ProgramRecord(_new_id(), time.time(), name, dof, speed, limits, [], owner)
        row = {
            "id": record.id,
            "created_at": record.created_at,
            "name": name,
            "dof": dof,
            "speed": speed,
            "limits": None if limits is None else json.dumps(limits),
            "owner": owner,
            "idempotency_key": idempotency_key,
        }
        try:
            with self._write() as conn:
                conn.execute(insert(programs), row)
        except IntegrityError:
            same = None if idempotency_key is None else self._program_for_key(idempotency_key)
            if same is None:
                raise
            return same  # the same key used at the same moment by another process
        return record

    def _program_for_key(self, idempotency_key: str) -> ProgramRecord | None:
        query = select(programs.c.id).where(programs.c.idempotency_key == idempotency_key)
        with self._read() as conn:
            found = conn.execute(query).scalar_one_or_none()
        return None if found is None else self.program(str(found))

    def program(self, program_id: str) -> ProgramRecord | None:
        """A program with its points, or None."""
        query = select(programs).where(programs.c.id == program_id)
        points = (
            select(
                program_points.c.position,
                program_points.c.joints,
                program_points.c.speed,
                program_points.c.dwell,
            )
            .where(program_points.c.program_id == program_id)
            .order_by(program_points.c.position)
        )
        with self._read() as conn:
            row = conn.execute(query).first()
            if row is None:
                return None
            rows = conn.execute(points).all()
        return _program(row._mapping, rows)

    def programs(self, limit: int, offset: int) -> tuple[int, list[ProgramRecord]]:
        """The total count and one page of programs (oldest first, points omitted)."""
        page = (
            select(programs)
            .order_by(programs.c.created_at, programs.c.id)
            .limit(limit)
            .offset(offset)
        )
        with self._read() as conn:
            total = int(conn.execute(select(func.count()).select_from(programs)).scalar_one())
            rows = conn.execute(page).all()
        return total, [_program(row._mapping, []) for row in rows]

    def add_point(
        self,
        program_id: str,
        joints: list[float],
        speed: float | None,
        max_points: int,
        idempotency_key: str | None = None,
        dwell: float | None = None,
    ) -> ProgramPointRecord | None:
        """Append a point (``dwell`` [s]: its own wait where it repeats); None if it is gone.

        Raises :class:`OverflowError` when the program already holds ``max_points``.
        A point recorded before with the same ``idempotency_key`` in this program
        is returned as it is, and nothing is appended (under the program's lock).
        """
        lock = select(programs.c.id).where(programs.c.id == program_id).with_for_update()
        count_query = (
            select(func.count())
            .select_from(program_points)
            .where(program_points.c.program_id == program_id)
        )
        with self._write() as conn:
            if conn.execute(lock).first() is None:
                return None
            if idempotency_key is not None:
                columns = program_points.c
                earlier = conn.execute(
                    select(columns.position, columns.joints, columns.speed, columns.dwell)
                    .where(columns.program_id == program_id)
                    .where(columns.idempotency_key == idempotency_key)
                ).first()
                if earlier is not None:
                    return _point(earlier)
            count = int(conn.execute(count_query).scalar_one())
            if count >= max_points:
                raise OverflowError(count)
            row = {
                "program_id": program_id,
                "position": count,
                "joints": json.dumps(joints),
                "speed": speed,
                "idempotency_key": idempotency_key,
                "dwell": dwell,
            }
            conn.execute(insert(program_points), row)
        return ProgramPointRecord(count, joints, speed, dwell)

    def delete_program(self, program_id: str) -> bool:
        """Delete a program and its points; False if there was none."""
        with self._write() as conn:
            result = conn.execute(delete(programs).where(programs.c.id == program_id))
        return result.rowcount > 0

    # -- navigation sessions ------------------------------------------------

    def put_navigation(self, session_id: str, blob: bytes, now: float) -> None:
        """Insert or replace a navigation session's state (an opaque blob) used at ``now``."""
        with self._write() as conn:
            changed = conn.execute(
                update(navigation_sessions)
                .where(navigation_sessions.c.id == session_id)
                .values(body=blob, updated=now)
            )
            if changed.rowcount == 0:
                row = {"id": session_id, "body": blob, "created": now, "updated": now}
                conn.execute(insert(navigation_sessions), row)

    def get_navigation(self, session_id: str) -> tuple[bytes, float] | None:
        """A session's blob and last use [s since the epoch], or None."""
        columns = (navigation_sessions.c.body, navigation_sessions.c.updated)
        query = select(*columns).where(navigation_sessions.c.id == session_id)
        with self._read() as conn:
            row = conn.execute(query).first()
        return None if row is None else (bytes(row[0]), float(row[1]))

    def delete_navigation(self, session_id: str) -> bool:
        """Delete a session; False if there was none."""
        query = delete(navigation_sessions).where(navigation_sessions.c.id == session_id)
        with self._write() as conn:
            return bool(conn.execute(query).rowcount > 0)

    def expire_navigation(self, older_than: float) -> int:
        """Delete the sessions last used before ``older_than`` (Unix time [s]); return how many."""
        query = delete(navigation_sessions).where(navigation_sessions.c.updated < older_than)
        with self._write() as conn:
            return int(conn.execute(query).rowcount)

    def count_navigation(self) -> int:
        """How many sessions are stored."""
        query = select(func.count()).select_from(navigation_sessions)
        with self._read() as conn:
            return int(conn.execute(query).scalar_one())


def _point(row: Sequence[Any]) -> ProgramPointRecord:
    """A point from its ``(position, joints, speed, dwell)`` row."""
    return ProgramPointRecord(
        int(row[0]),
        json.loads(row[1]),
        None if row[2] is None else float(row[2]),
        None if row[3] is None else float(row[3]),
    )


def _program(row: Any, points: Sequence[Any]) -> ProgramRecord:
    return ProgramRecord(
        id=str(row["id"]),
        created_at=float(row["created_at"]),
        name=str(row["name"]),
        dof=int(row["dof"]),
        speed=None if row["speed"] is None else float(row["speed"]),
        limits=None if row["limits"] is None else json.loads(row["limits"]),
        points=[_point(p) for p in points],
        owner=row["owner"],
    )
