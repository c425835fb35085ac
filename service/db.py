"""Database engines and migrations: SQLite (embedded default) or PostgreSQL.

``WAYPATH_DATABASE_URL`` selects the database: ``sqlite:///PATH`` (the file,
WAL mode, every commit synced) or ``postgresql+psycopg://user@host/db``.
:func:`upgrade` applies the Alembic migrations in ``service/migrations/``;
the service runs it at start-up, and ``python -m service.db upgrade`` (or
``current``) runs it by hand. Several processes starting at once on one
database are serialized: a PostgreSQL advisory lock, or a lock file beside
the SQLite database.
"""

from __future__ import annotations

import argparse
import fcntl
import sys
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from sqlalchemy import Engine, create_engine, event, text
from sqlalchemy.engine import make_url
from sqlalchemy.pool import StaticPool

__all__ = [
    "LOCAL_POSTGRES",
    "current_revision",
    "is_sqlite",
    "make_engine",
    "scratch_postgres",
    "sqlite_path",
    "upgrade",
]

MIGRATIONS = Path(__file__).resolve().parent / "migrations"
#: Key of the PostgreSQL advisory lock that serializes migrations ("waypath" in ASCII).
_MIGRATION_LOCK = 0x7761797061746800


def sqlite_path(database_url: str) -> str:
    """The file path of a ``sqlite:///PATH`` URL (``sqlite:////abs/path`` for absolute ones)."""
    prefix = "sqlite:///"
    if not database_url.startswith(prefix) or len(database_url) == len(prefix):
        raise ValueError(
            f"database_url = {database_url!r} is not a SQLite URL; use sqlite:///PATH "
            "(WAYPATH_DATABASE_URL)"
        )
    return database_url[len(prefix) :]


def is_sqlite(database_url: str) -> bool:
    """Whether the URL names a SQLite database."""
    return database_url.startswith("sqlite")


def _sqlite_pragmas(dbapi_connection: Any, _record: Any) -> None:
    cursor = dbapi_connection.cursor()
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.execute("PRAGMA synchronous=FULL")
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.execute("PRAGMA busy_timeout=10000")
    cursor.close()


def make_engine(database_url: str) -> Engine:
    """An engine for the URL; a SQLite one runs in autocommit (transactions are explicit)."""
    if is_sqlite(database_url):
        path = sqlite_path(database_url)
        options: dict[str, Any] = {"connect_args": {"check_same_thread": False}}
        if path == ":memory:":
            options["poolclass"] = StaticPool
        else:
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        engine = create_engine(database_url, isolation_level="AUTOCOMMIT", **options)
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    url = make_url(database_url)
    if url.get_backend_name() != "postgresql":
        raise ValueError(
            f"database_url = {database_url!r} is not supported; use sqlite:///PATH or "
            "postgresql+psycopg://USER@HOST/DB (WAYPATH_DATABASE_URL)"
        )
    return create_engine(url, pool_pre_ping=True, pool_size=5, max_overflow=10)


@contextmanager
def _migration_lock(engine: Engine) -> Iterator[None]:
    if engine.dialect.name == "sqlite":
        path = sqlite_path(str(engine.url))
        if path == ":memory:":
            yield
            return
        with open(f"{path}.migrate-lock", "a+b") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
        return
    with engine.connect() as conn:
        conn.execute(text("SELECT pg_advisory_lock(:key)"), {"key": _MIGRATION_LOCK})
        conn.commit()
        try:
            yield
        finally:
            conn.execute(text("SELECT pg_advisory_unlock(:key)"), {"key": _MIGRATION_LOCK})
            conn.commit()


def upgrade(engine: Engine, revision: str = "head") -> None:
    """Apply the migrations up to ``revision`` (one process at a time)."""
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS))
    with _migration_lock(engine), engine.connect() as conn:
        if engine.dialect.name == "sqlite":  # autocommit engine: let Alembic hold a transaction
            conn = conn.execution_options(isolation_level="SERIALIZABLE")
        config.attributes["connection"] = conn
        command.upgrade(config, revision)
        conn.commit()


def current_revision(engine: Engine) -> str | None:
    """The revision the database is at (None before the first migration)."""
    with engine.connect() as conn:
        return MigrationContext.configure(conn).get_current_revision()


#: The PostgreSQL server every development and CI machine runs (trust authentication).
LOCAL_POSTGRES = "postgresql+psycopg://postgres@127.0.0.1:5432/test"


@contextmanager
def scratch_postgres(server_url: str, prefix: str = "waypath_scratch") -> Iterator[str]:
    """A new PostgreSQL database with a random name on ``server_url``'s server; its URL; dropped.

    ``server_url`` names any database there to connect to for ``CREATE DATABASE``.
    A server that does not answer raises (sqlalchemy's ``OperationalError``).
    The storage tests and the load test's replica rows use it.
    """
    server = make_url(server_url)
    admin = create_engine(server, isolation_level="AUTOCOMMIT")
    name = f"{prefix}_{uuid.uuid4().hex[:16]}"
    try:
        with admin.connect() as conn:
            conn.execute(text(f'CREATE DATABASE "{name}"'))
    except Exception:
        admin.dispose()
        raise
    try:
        yield server.set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


def main(argv: list[str] | None = None) -> int:
    """``python -m service.db upgrade|current [--url URL]`` (default: the settings' URL)."""
    from service.settings import get_settings

    parser = argparse.ArgumentParser(prog="python -m service.db")
    parser.add_argument("action", choices=["upgrade", "current"])
    parser.add_argument("--url", default=None, help="database URL (default WAYPATH_DATABASE_URL)")
    args = parser.parse_args(argv)
    engine = make_engine(args.url or get_settings().database_url)
    try:
        if args.action == "upgrade":
            upgrade(engine)
        print(current_revision(engine))
    finally:
        engine.dispose()
    return 0


if __name__ == "__main__":
    sys.exit(main())
