"""A burst of requests waits for the API process's few database connections
instead of opening more than the database allows; a request that waits too
long, or finds the database unable to answer, gets a 503 that says so."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from sqlalchemy import event, select

from pcail_service import db
from pcail_service.db import get_engine, session_factory
from pcail_service.testing import make_settings, start_api


def test_a_burst_shares_the_pool_and_never_opens_more_connections(
    tmp_path, db_url
) -> None:
    """Before the limit, 16 concurrent reads held up to 16 connections of one
    process (PostgreSQL's 100 ran out at 4 processes: 500, "too many clients")."""
    api = start_api(make_settings(tmp_path, db_url, db_pool_size=2))
    engine = get_engine(api.settings.sqlalchemy_url, requests=True)
    lock, out, most = threading.Lock(), [0], [0]

    def checkout(*_args) -> None:
        with lock:
            out[0] += 1
            most[0] = max(most[0], out[0])

    def checkin(*_args) -> None:
        with lock:
            out[0] -= 1

    event.listen(engine, "checkout", checkout)
    event.listen(engine, "checkin", checkin)
    try:
        with api.client, ThreadPoolExecutor(16) as threads:
            answers = threads.map(lambda _: api.call("GET", "/runs"), range(48))
            codes = [a.status_code for a in answers]
    finally:
        event.remove(engine, "checkout", checkout)
        event.remove(engine, "checkin", checkin)
    assert codes == [200] * 48
    assert 1 <= most[0] <= 2


def test_no_free_connection_in_time_is_a_503_that_says_so(tmp_path, db_url) -> None:
    settings = make_settings(tmp_path, db_url, db_pool_size=1, db_pool_timeout_s=0.3)
    api = start_api(settings)
    with api.client:
        only_connection = get_engine(settings.sqlalchemy_url, requests=True)
        with only_connection.connect():
            busy = api.call("GET", "/runs")
        assert busy.status_code == 503
        assert busy.headers["retry-after"] == "5"
        assert "every connection of this API process" in busy.json()["detail"]
        assert "PCAIL_DB_POOL_SIZE" in busy.json()["detail"]
        assert api.call("GET", "/runs").status_code == 200


def test_a_database_that_cannot_answer_is_a_503(tmp_path, sqlite_url) -> None:
    settings = make_settings(tmp_path, sqlite_url)
    api = start_api(settings)
    with api.client:
        get_engine(settings.sqlalchemy_url, requests=True).dispose()
        get_engine(settings.sqlalchemy_url).dispose()
        database = Path(settings.sqlalchemy_url.removeprefix("sqlite:///"))
        for suffix in ("", "-wal", "-shm"):
            Path(f"{database}{suffix}").unlink(missing_ok=True)
        database.mkdir()  # a folder where the file was: SQLite cannot open it
        gone = api.call("GET", "/runs")
    assert gone.status_code == 503, gone.text
    assert gone.headers["retry-after"] == "5"
    assert "could not answer" in gone.json()["detail"]


def test_more_requests_than_threads_never_wait_out_the_pool(tmp_path, db_url) -> None:
    """64 requests at once on one connection: each request holds its
    connection across several thread-pool hops, so before requests were
    admitted only as many at a time as the pool has connections, the 40
    threads all waited for the one connection while its holder waited for a
    thread, until the pool's timeout answered 503."""
    settings = make_settings(tmp_path, db_url, db_pool_size=1, db_pool_timeout_s=3)
    api = start_api(settings)
    with api.client, ThreadPoolExecutor(64) as threads:
        answers = threads.map(lambda _: api.call("GET", "/runs"), range(128))
        codes = [a.status_code for a in answers]
    assert codes == [200] * 128


def test_short_sessions_never_take_a_request_connection(tmp_path, db_url) -> None:
    """Every session opened with ``session_factory`` (token checks, leases,
    feeds, the reaper, code yet to be written) is on an engine of its own:
    with the request engine's only connection held, one still opens at once.
    When the request engine was the default one, such a session waited for
    the held connection and timed out."""
    settings = make_settings(tmp_path, db_url, db_pool_size=1, db_pool_timeout_s=0.3)
    api = start_api(settings)
    url = settings.sqlalchemy_url
    with api.client, get_engine(url, requests=True).connect():
        with session_factory(url)() as session:
            assert session.execute(select(1)).scalar_one() == 1
        waited = api.call("GET", "/runs")
    assert waited.status_code == 503  # the request itself waits for its own pool


def test_a_dead_idle_connection_is_replaced_before_use(
    tmp_path, pg_url, restart_postgres, monkeypatch
) -> None:
    """A connection that sat in the pool past IDLE_PING_S is pinged first:
    the request after a restart gets a new connection and a 200."""
    api = start_api(make_settings(tmp_path, pg_url))
    with api.client:
        assert api.call("GET", "/runs").status_code == 200
        restart_postgres()
        monkeypatch.setattr(db, "IDLE_PING_S", 0.0)
        assert api.call("GET", "/runs").status_code == 200


def test_a_connection_in_steady_use_is_not_pinged(
    tmp_path, pg_url, restart_postgres
) -> None:
    """Within IDLE_PING_S of its last use a connection is not pinged (a ping
    per checkout was a round trip in four of a read's), so one that died in
    the meantime fails its request, a 503, and the pool starts afresh."""
    api = start_api(make_settings(tmp_path, pg_url))
    with api.client:
        assert api.call("GET", "/runs").status_code == 200
        restart_postgres()
        lost = api.call("GET", "/runs")
        assert lost.status_code == 503, lost.text
        assert "could not answer" in lost.json()["detail"]
        assert api.call("GET", "/runs").status_code == 200
