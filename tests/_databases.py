"""Databases for the storage tests: a SQLite file, and a fresh PostgreSQL database.

The PostgreSQL server is ``WAYPATH_TEST_DATABASE_URL`` (a URL of a database to
connect to for ``CREATE DATABASE``), by default the local one on
127.0.0.1:5432. Each test gets its own database with a random name, dropped
after. Where no server answers, the PostgreSQL tests skip with the reason,
except under CI or with ``WAYPATH_TEST_DATABASE_URL`` set, where they fail.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

__all__ = ["DEFAULT_SERVER", "fresh_database", "postgres_database"]

DEFAULT_SERVER = "postgresql+psycopg://postgres@127.0.0.1:5432/test"


def _server() -> str:
    return os.environ.get("WAYPATH_TEST_DATABASE_URL") or DEFAULT_SERVER


def _must_run() -> bool:
    return bool(os.environ.get("CI") or os.environ.get("WAYPATH_TEST_DATABASE_URL"))


@contextmanager
def postgres_database() -> Iterator[str]:
    """Create a database with a random name; yield its URL; drop it."""
    server = make_url(_server())
    admin = create_engine(server, isolation_level="AUTOCOMMIT")
    name = f"waypath_test_{uuid.uuid4().hex[:16]}"
    try:
        with admin.connect() as conn:
            conn.execute(text(f'CREATE DATABASE "{name}"'))
    except Exception as exc:
        admin.dispose()
        if _must_run():
            raise
        pytest.skip(f"no PostgreSQL server answers at {server.render_as_string()}: {exc}")
    try:
        yield server.set(database=name).render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


@contextmanager
def fresh_database(kind: str, folder: str) -> Iterator[str]:
    """The URL of an empty database of ``kind`` (``sqlite`` in ``folder``, or ``postgresql``)."""
    if kind == "sqlite":
        yield f"sqlite:///{folder}/waypath.sqlite3"
        return
    with postgres_database() as url:
        yield url
