"""The worker's reporter writes progress with the iteration's metrics; the
run's ``progress_total`` stays as the API wrote it; it links a run's keys
once, and every key it wrote is listed."""

from __future__ import annotations

import math

from sqlalchemy import event

from pcail_service import metrics
from pcail_service.artifacts import make_store
from pcail_service.db import get_engine, session_factory
from pcail_service.models import Run
from pcail_service.server import prepare
from pcail_service.testing import make_settings
from pcail_workers.reporter import DatabaseReporter


def test_progress_is_written_with_the_iterations_points(tmp_path, sqlite_url):
    settings = make_settings(tmp_path, sqlite_url)
    prepare(settings)
    factory = session_factory(settings.sqlalchemy_url)
    with factory() as session, session.begin():
        run = Run(
            algo="pcail",
            env_id="Pendulum-v1",
            config={},
            status="running",
            progress_total=20480,
        )
        session.add(run)
        session.flush()
        session.expunge(run)
    # No heartbeat thread: only on_progress can have written the progress.
    reporter = DatabaseReporter(factory, make_store(settings), run, heartbeat_s=3600)
    reporter.on_metrics(0, {"time/timesteps": 4096.0, "eval/return_mean": -900.0})
    reporter.on_progress(4096, 99999)
    with factory() as session:
        stored = session.get(Run, run.id)
        assert (stored.progress_done, stored.progress_total) == (4096, 20480)
    assert reporter.points_written == 2


def test_keys_are_linked_once_and_every_key_is_listed(tmp_path, sqlite_url):
    """After its first iteration the reporter skips the link statement while
    the keys are the same; a key that appears later, or whose first value
    was not finite (not written), is still linked and listed."""
    settings = make_settings(tmp_path, sqlite_url)
    prepare(settings)
    factory = session_factory(settings.sqlalchemy_url)
    with factory() as session, session.begin():
        run = Run(algo="gail", env_id="Pendulum-v1", config={}, status="running")
        session.add(run)
        session.flush()
        session.expunge(run)
    reporter = DatabaseReporter(factory, make_store(settings), run, heartbeat_s=3600)
    links: list[str] = []

    def count(_conn, _cursor, statement, *_args) -> None:
        if "run_metric_keys" in statement and statement.lstrip().startswith("INSERT"):
            links.append(statement)

    engine = get_engine(settings.sqlalchemy_url)
    event.listen(engine, "before_cursor_execute", count)
    try:
        reporter.on_metrics(0, {"a": 1.0, "late": math.nan})
        reporter.on_progress(1, 4)
        reporter.on_metrics(1, {"a": 2.0})
        reporter.on_progress(2, 4)
        assert len(links) == 1  # the second iteration linked nothing
        reporter.on_metrics(2, {"a": 3.0, "late": 0.5, "new": 7.0})
        reporter.on_progress(3, 4)
        assert len(links) == 2
    finally:
        event.remove(engine, "before_cursor_execute", count)
    with factory() as session:
        assert metrics.run_keys(session, run.id) == ["a", "late", "new"]
    assert reporter.points_written == 5
