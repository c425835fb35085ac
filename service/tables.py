"""The database tables (SQLAlchemy Core), one :class:`~sqlalchemy.MetaData` for all.

The schema itself is made and changed only by the Alembic migrations in
``service/migrations/``; these definitions are what the queries in
:mod:`service.storage` are written against, and must match the latest
migration (``tests/service/test_storage.py`` checks they do).
"""

from __future__ import annotations

from sqlalchemy import (
    Column,
    Float,
    ForeignKey,
    Integer,
    LargeBinary,
    MetaData,
    String,
    Table,
    Text,
    UniqueConstraint,
)

__all__ = ["metadata", "navigation_sessions", "program_points", "programs", "trajectories"]

metadata = MetaData()

#: A stored answer: the full JSON the client received, and the motion for tables and streams.
trajectories = Table(
    "trajectories",
    metadata,
    Column("id", String(64), primary_key=True),
    Column("created_at", Float, nullable=False, index=True),
    Column("dof", Integer, nullable=False),
    Column("breakpoints", Text, nullable=False),
    Column("coefficients", Text, nullable=False),
    Column("body", Text, nullable=False),
    Column("owner", String(128), nullable=True),
    Column("size_bytes", Integer, nullable=True),
    Column("idempotency_key", String(256), nullable=True),
    UniqueConstraint("idempotency_key", name="uq_trajectories_idempotency_key"),
)

#: A taught program; its points live in :data:`program_points`.
programs = Table(
    "programs",
    metadata,
    Column("id", String(64), primary_key=True),
    Column("created_at", Float, nullable=False),
    Column("name", Text, nullable=False),
    Column("dof", Integer, nullable=False),
    Column("speed", Float, nullable=True),
    Column("limits", Text, nullable=True),
    Column("owner", String(128), nullable=True),
    Column("idempotency_key", String(256), nullable=True),
    UniqueConstraint("idempotency_key", name="uq_programs_idempotency_key"),
)

#: One taught point; ``position`` is its place in the program (0, 1, 2, ... without gaps).
program_points = Table(
    "program_points",
    metadata,
    Column(
        "program_id",
        String(64),
        ForeignKey("programs.id", ondelete="CASCADE"),
        primary_key=True,
    ),
    Column("position", Integer, primary_key=True),
    Column("joints", Text, nullable=False),
    Column("speed", Float, nullable=True),
    Column("idempotency_key", String(256), nullable=True),
    Column("dwell", Float, nullable=True),
    UniqueConstraint("program_id", "idempotency_key", name="uq_program_points_idempotency_key"),
)

#: A navigation session's state, an opaque blob its owner (the navigation routes) encodes.
navigation_sessions = Table(
    "navigation_sessions",
    metadata,
    Column("id", String(64), primary_key=True),
    Column("body", LargeBinary, nullable=False),
    Column("created", Float, nullable=False),
    Column("updated", Float, nullable=False, index=True),
)
