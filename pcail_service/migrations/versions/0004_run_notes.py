"""run notes: a free-text note per run (the dashboard's run page)

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-17
"""

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0004"
down_revision: str | None = "0003"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    """Add ``runs.notes`` (empty for existing runs)."""
    with op.batch_alter_table("runs") as batch:
        batch.add_column(
            sa.Column("notes", sa.Text(), nullable=False, server_default="")
        )


def downgrade() -> None:
    """Drop ``runs.notes``."""
    with op.batch_alter_table("runs") as batch:
        batch.drop_column("notes")
