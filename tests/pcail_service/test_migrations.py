"""Migrations build exactly the models' schema and revert cleanly, on both databases."""

from __future__ import annotations

from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import inspect

from pcail_service.db import get_engine
from pcail_service.migrate import downgrade, upgrade
from pcail_service.models import Base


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


def test_emails_differing_in_case_stop_the_upgrade(db_url: str) -> None:
    import pytest
    from sqlalchemy import text

    upgrade(db_url, "0002")
    engine = get_engine(db_url)
    insert = text(
        "INSERT INTO users (email, full_name, password_hash, role, is_active, "
        "created_at) VALUES (:e, '', 'x', 'researcher', true, '2026-01-01')"
    )
    with engine.begin() as conn:
        for email in ("Ann@X.org", "ann@x.org", "Bob@X.org"):
            conn.execute(insert, {"e": email})
    with pytest.raises(RuntimeError, match=r"Ann@X\.org \(id 1\), ann@x\.org"):
        upgrade(db_url)
    with engine.begin() as conn:
        conn.execute(text("DELETE FROM users WHERE email = 'ann@x.org'"))
    upgrade(db_url)
    with engine.connect() as conn:
        emails = conn.execute(text("SELECT email FROM users ORDER BY id")).scalars()
        assert list(emails) == ["ann@x.org", "bob@x.org"]


def test_embedded_data_dir_and_database_are_private(tmp_path) -> None:
    from pcail_service.server import prepare
    from pcail_service.settings import Settings

    settings = Settings(
        data_dir=tmp_path / "var",
        admin_password="admin-password",
        bundled_datasets_dir=tmp_path / "none",
    )
    prepare(settings)
    assert (settings.data_dir.stat().st_mode & 0o777) == 0o700
    assert ((settings.data_dir / "pcail.sqlite").stat().st_mode & 0o777) == 0o600
