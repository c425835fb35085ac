"""Databases for the storage tests: a SQLite file, and a fresh PostgreSQL database.

The PostgreSQL server is ``WAYPATH_TEST_DATABASE_URL`` (a URL of a database to
connect to for ``CREATE DATABASE``), by default the local one on
127.0.0.1:5432. Each test gets its own database with a random name, dropped
after. Where no server answers, the PostgreSQL tests skip with the reason,
except under CI or with ``WAYPATH_TEST_DATABASE_URL`` set, where they fail.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager

import pytest
from sqlalchemy.engine import make_url

from service.db import LOCAL_POSTGRES, scratch_postgres

__all__ = ["DEFAULT_SERVER", "fresh_database", "postgres_database"]

DEFAULT_SERVER = LOCAL_POSTGRES


def _server() -> str:
    return os.environ.get("WAYPATH_TEST_DATABASE_URL") or DEFAULT_SERVER


def _must_run() -> bool:
    return bool(os.environ.get("CI") or os.environ.get("WAYPATH_TEST_DATABASE_URL"))


@contextmanager
def postgres_database() -> Iterator[str]:
    """Create a database with a random name; yield its URL; drop it (or skip, as above)."""
    with ExitStack() as stack:
        try:
            url = stack.enter_context(scratch_postgres(_server(), prefix="waypath_test"))
        except Exception as exc:
            if _must_run():
                raise
            shown = make_url(_server()).render_as_string()
            pytest.skip(f"no PostgreSQL server answers at {shown}: {exc}")
        yield url


@contextmanager
def fresh_database(kind: str, folder: str) -> Iterator[str]:
    """The URL of an empty database of ``kind`` (``sqlite`` in ``folder``, or ``postgresql``)."""
    if kind == "sqlite":
        yield f"sqlite:///{folder}/waypath.sqlite3"
        return
    with postgres_database() as url:
        yield url
