"""label campaigns: items with overlap, answers, gold; label-set provenance

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-24
"""

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0005"
down_revision: str | None = "0004"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    """Add ``label_sets.provenance`` and the campaign tables."""
    with op.batch_alter_table("label_sets") as batch:
        batch.add_column(
            sa.Column("provenance", sa.JSON(), nullable=False, server_default="{}")
        )
    op.create_table(
        "label_campaigns",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "dataset_id",
            sa.Integer(),
            sa.ForeignKey("datasets.id", ondelete="CASCADE"),
            nullable=False,
        ),
        sa.Column("name", sa.String(200), nullable=False),
        sa.Column("fraction", sa.Float(), nullable=False),
        sa.Column("segment_length", sa.Integer(), nullable=False),
        sa.Column("overlap", sa.Float(), nullable=False),
        sa.Column("raters", sa.Integer(), nullable=False),
        sa.Column("rule", sa.String(16), nullable=False),
        sa.Column("use_suggestion", sa.Boolean(), nullable=False),
        sa.Column("seed", sa.Integer(), nullable=False),
        sa.Column("frozen_at", sa.DateTime(), nullable=True),
        sa.Column(
            "label_set_id",
            sa.Integer(),
            sa.ForeignKey("label_sets.id", ondelete="SET NULL"),
            nullable=True,
        ),
        sa.Column(
            "created_by_id",
            sa.Integer(),
            sa.ForeignKey("users.id", ondelete="SET NULL"),
            nullable=True,
        ),
        sa.Column("created_at", sa.DateTime(), nullable=False),
        sa.UniqueConstraint(
            "dataset_id", "name", name=op.f("uq_label_campaigns_dataset_id")
        ),
        sa.CheckConstraint(
            "rule IN ('majority', 'unanimous')", name=op.f("ck_label_campaigns_rule")
        ),
    )
    op.create_table(
        "campaign_items",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "campaign_id",
            sa.Integer(),
            sa.ForeignKey("label_campaigns.id", ondelete="CASCADE"),
            nullable=False,
        ),
        sa.Column("position", sa.Integer(), nullable=False),
        sa.Column("trajectory", sa.Integer(), nullable=False),
        sa.Column("t0", sa.Integer(), nullable=False),
        sa.Column("t1", sa.Integer(), nullable=False),
        sa.Column("gold", sa.Float(), nullable=True),
        sa.Column("resolution", sa.Float(), nullable=True),
        sa.Column(
            "resolved_by_id",
            sa.Integer(),
            sa.ForeignKey("users.id", ondelete="SET NULL"),
            nullable=True,
        ),
        sa.Column("resolved_at", sa.DateTime(), nullable=True),
        sa.CheckConstraint("t1 > t0", name=op.f("ck_campaign_items_span")),
    )
    op.create_index(
        "ix_campaign_items_campaign", "campaign_items", ["campaign_id", "position"]
    )
    op.create_table(
        "campaign_answers",
        sa.Column("id", sa.Integer(), primary_key=True),
        sa.Column(
            "item_id",
            sa.Integer(),
            sa.ForeignKey("campaign_items.id", ondelete="CASCADE"),
            nullable=False,
        ),
        sa.Column(
            "user_id",
            sa.Integer(),
            sa.ForeignKey("users.id", ondelete="SET NULL"),
            nullable=True,
        ),
        sa.Column("labeler", sa.String(255), nullable=False),
        sa.Column("label", sa.Float(), nullable=True),
        sa.Column("answered_at", sa.DateTime(), nullable=True),
        sa.UniqueConstraint(
            "item_id", "labeler", name=op.f("uq_campaign_answers_item_id")
        ),
        sa.CheckConstraint(
            "label IS NULL OR label IN (0, 1)", name=op.f("ck_campaign_answers_label")
        ),
    )
    op.create_index(
        "ix_campaign_answers_user", "campaign_answers", ["user_id", "label"]
    )


def downgrade() -> None:
    """Drop the campaign tables and ``label_sets.provenance``."""
    op.drop_table("campaign_answers")
    op.drop_table("campaign_items")
    op.drop_table("label_campaigns")
    with op.batch_alter_table("label_sets") as batch:
        batch.drop_column("provenance")
