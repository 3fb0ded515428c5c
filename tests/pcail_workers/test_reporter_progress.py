"""The worker's reporter writes progress with the iteration's metrics; the
run's ``progress_total`` stays as the API wrote it."""

from __future__ import annotations

from pcail_service.artifacts import make_store
from pcail_service.db import session_factory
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
