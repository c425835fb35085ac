"""The schema the standard-library storage made (created only where missing).

Revision ID: 0001
Revises:
Create Date: 2026-12-17
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0001"
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    """Create the three tables a database from before the migrations may already hold."""
    existing = set(sa.inspect(op.get_bind()).get_table_names())
    if "trajectories" not in existing:
        op.create_table(
            "trajectories",
            sa.Column("id", sa.String(64), primary_key=True),
            sa.Column("created_at", sa.Float, nullable=False),
            sa.Column("dof", sa.Integer, nullable=False),
            sa.Column("breakpoints", sa.Text, nullable=False),
            sa.Column("coefficients", sa.Text, nullable=False),
            sa.Column("body", sa.Text, nullable=False),
        )
    if "programs" not in existing:
        op.create_table(
            "programs",
            sa.Column("id", sa.String(64), primary_key=True),
            sa.Column("created_at", sa.Float, nullable=False),
            sa.Column("name", sa.Text, nullable=False),
            sa.Column("dof", sa.Integer, nullable=False),
            sa.Column("speed", sa.Float, nullable=True),
            sa.Column("limits", sa.Text, nullable=True),
        )
    if "program_points" not in existing:
        op.create_table(
            "program_points",
            sa.Column(
                "program_id",
                sa.String(64),
                sa.ForeignKey("programs.id", ondelete="CASCADE"),
                primary_key=True,
            ),
            sa.Column("position", sa.Integer, primary_key=True),
            sa.Column("joints", sa.Text, nullable=False),
            sa.Column("speed", sa.Float, nullable=True),
        )


def downgrade() -> None:
    """Drop the three tables."""
    op.drop_table("program_points")
    op.drop_table("programs")
    op.drop_table("trajectories")
