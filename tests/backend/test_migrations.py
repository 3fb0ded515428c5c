"""Migrations build exactly the models' schema and revert cleanly, on both databases."""

from __future__ import annotations

from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import inspect

from backend.db import get_engine
from backend.migrate import downgrade, upgrade
from backend.models import Base


def test_upgrade_matches_models_and_downgrade_empties(db_url: str) -> None:
    upgrade(db_url)
    engine = get_engine(db_url)
    with engine.connect() as conn:
        diff = compare_metadata(MigrationContext.configure(conn), Base.metadata)
    assert diff == []
    assert set(Base.metadata.tables) <= set(inspect(engine).get_table_names())

    downgrade(db_url)
    engine.dispose()
    assert set(inspect(engine).get_table_names()) <= {"alembic_version"}

    upgrade(db_url)
    assert "runs" in inspect(engine).get_table_names()
