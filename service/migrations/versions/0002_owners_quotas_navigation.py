"""Owners, answer sizes and idempotency keys; navigation sessions.

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-17
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    """Add the columns quotas, retention and access control need, and the sessions table."""
    with op.batch_alter_table("trajectories") as batch:
        batch.add_column(sa.Column("owner", sa.String(128), nullable=True))
        batch.add_column(sa.Column("size_bytes", sa.Integer, nullable=True))
        batch.add_column(sa.Column("idempotency_key", sa.String(256), nullable=True))
        batch.create_unique_constraint("uq_trajectories_idempotency_key", ["idempotency_key"])
        batch.create_index("ix_trajectories_created_at", ["created_at"])
    with op.batch_alter_table("programs") as batch:
        batch.add_column(sa.Column("owner", sa.String(128), nullable=True))
    op.create_table(
        "navigation_sessions",
        sa.Column("id", sa.String(64), primary_key=True),
        sa.Column("body", sa.LargeBinary, nullable=False),
        sa.Column("created", sa.Float, nullable=False),
        sa.Column("updated", sa.Float, nullable=False),
    )
    op.create_index("ix_navigation_sessions_updated", "navigation_sessions", ["updated"])


def downgrade() -> None:
    """Drop what :func:`upgrade` added."""
    op.drop_index("ix_navigation_sessions_updated", "navigation_sessions")
    op.drop_table("navigation_sessions")
    with op.batch_alter_table("programs") as batch:
        batch.drop_column("owner")
    with op.batch_alter_table("trajectories") as batch:
        batch.drop_index("ix_trajectories_created_at")
        batch.drop_constraint("uq_trajectories_idempotency_key", type_="unique")
        batch.drop_column("idempotency_key")
        batch.drop_column("size_bytes")
        batch.drop_column("owner")
