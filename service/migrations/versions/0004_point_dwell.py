"""A dwell per taught point (how long the robot waits where a point repeats).

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-17
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0004"
down_revision = "0003"
branch_labels = None
depends_on = None


def upgrade() -> None:
    """Add ``program_points.dwell`` (null: the replay's dwell)."""
    with op.batch_alter_table("program_points") as batch:
        batch.add_column(sa.Column("dwell", sa.Float, nullable=True))


def downgrade() -> None:
    """Drop ``program_points.dwell``."""
    with op.batch_alter_table("program_points") as batch:
        batch.drop_column("dwell")
