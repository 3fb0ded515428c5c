"""emails compared case-insensitively; users may be made to change a password

Emails are stored lower-cased from now on. Two accounts whose emails differ
only in case cannot both stay: the migration refuses to start, naming them,
so that an admin merges or renames them first (nothing is merged silently).

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-17
"""

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0003"
down_revision: str | None = "0002"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    """Apply this revision."""
    bind = op.get_bind()
    clashes = bind.execute(
        sa.text(
            "SELECT lower(email) AS folded, count(*) FROM users "
            "GROUP BY lower(email) HAVING count(*) > 1"
        )
    ).all()
    if clashes:
        names = []
        for folded, _ in clashes:
            rows = bind.execute(
                sa.text("SELECT id, email FROM users WHERE lower(email) = :e"),
                {"e": folded},
            ).all()
            names.append(", ".join(f"{email} (id {id_})" for id_, email in rows))
        raise RuntimeError(
            "emails are now compared case-insensitively, and these accounts "
            "differ only in case: " + "; ".join(names) + ". Rename or delete "
            "all but one of each before upgrading."
        )
    bind.execute(sa.text("UPDATE users SET email = lower(email)"))
    with op.batch_alter_table("users") as batch:
        batch.add_column(
            sa.Column(
                "must_change_password",
                sa.Boolean(),
                nullable=False,
                server_default=sa.false(),
            )
        )


def downgrade() -> None:
    """Undo this revision (emails stay lower-cased)."""
    with op.batch_alter_table("users") as batch:
        batch.drop_column("must_change_password")
