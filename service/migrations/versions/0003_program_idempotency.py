"""Idempotency keys on programs and taught points.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-17
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0003"
down_revision = "0002"
branch_labels = None
depends_on = None


def upgrade() -> None:
    """A program's key is unique; a point's key is unique within its program."""
    with op.batch_alter_table("programs") as batch:
        batch.add_column(sa.Column("idempotency_key", sa.String(256), nullable=True))
        batch.create_unique_constraint("uq_programs_idempotency_key", ["idempotency_key"])
    with op.batch_alter_table("program_points") as batch:
        batch.add_column(sa.Column("idempotency_key", sa.String(256), nullable=True))
        batch.create_unique_constraint(
            "uq_program_points_idempotency_key", ["program_id", "idempotency_key"]
        )


def downgrade() -> None:
    """Drop what :func:`upgrade` added."""
    with op.batch_alter_table("program_points") as batch:
        batch.drop_constraint("uq_program_points_idempotency_key", type_="unique")
        batch.drop_column("idempotency_key")
    with op.batch_alter_table("programs") as batch:
        batch.drop_constraint("uq_programs_idempotency_key", type_="unique")
        batch.drop_column("idempotency_key")
