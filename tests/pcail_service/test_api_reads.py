"""Cheap reads: the run list's summaries and ETags, downsampled series by
``points``, finished runs' series answers remembered and shared."""

from __future__ import annotations

import sqlite3
from collections.abc import Iterator
from datetime import timedelta

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import event, select

from pcail_service import metrics
from pcail_service.db import get_engine, session_factory
from pcail_service.main import create_app
from pcail_service.models import Run, RunTag, SeriesAnswer, utcnow
from pcail_service.testing import make_settings, start_api


@pytest.fixture
def api(tmp_path, db_url) -> Iterator:
    """The service on SQLite and on PostgreSQL."""
    service = start_api(make_settings(tmp_path, db_url))
    with service.client:
        yield service


@pytest.fixture
def runs(api) -> list[int]:
    ids = []
    with session_factory(api.settings.sqlalchemy_url)() as session:
        for seed in (3, 4):
            run = Run(
                name=f"seed {seed}",
                algo="gail",
                env_id="Pendulum-v1",
                config={
                    "seed": seed,
                    "dataset": "/srv/data/secret.npz",
                    "big": [0] * 500,
                },
                traceback="Traceback: boom",
                notes="a note",
                tags=[RunTag(tag="b"), RunTag(tag="a")],
            )
            session.add(run)
            session.flush()
            ids.append(run.id)
        session.commit()
    return ids


def test_run_list_is_a_summary_and_the_run_has_the_whole_record(api, runs) -> None:
    page = api.call("GET", "/runs", "labeler").json()
    assert page["count"] == 2
    first = page["data"][0]
    assert first["id"] == runs[1] and first["seed"] == 4
    assert first["tags"] == ["a", "b"]
    for left_out in ("config", "traceback", "notes"):
        assert left_out not in first
    assert first["progress_total"] == 0 and first["status"] == "pending"
    full = api.call("GET", f"/runs/{runs[1]}").json()
    assert full["config"]["seed"] == 4 and full["traceback"] == "Traceback: boom"
    assert len(full["config"]["big"]) == 500


def test_run_list_etag_answers_304_until_a_run_changes(api, runs) -> None:
    first = api.call("GET", "/runs", params={"limit": 50})
    tag = first.headers["etag"]
    assert first.headers["cache-control"] == "private, no-cache"
    again = api.call(
        "GET", "/runs", params={"limit": 50}, headers={"If-None-Match": tag}
    )
    assert again.status_code == 304 and again.content == b""
    assert again.headers["etag"] == tag
    other = api.call(
        "GET", "/runs", params={"limit": 1}, headers={"If-None-Match": tag}
    )
    assert other.status_code == 200  # another page, another tag
    with session_factory(api.settings.sqlalchemy_url)() as session:
        session.get(Run, runs[0]).progress_done = 7
        session.commit()
    changed = api.call(
        "GET", "/runs", params={"limit": 50}, headers={"If-None-Match": tag}
    )
    assert changed.status_code == 200 and changed.headers["etag"] != tag
    by_id = {r["id"]: r for r in changed.json()["data"]}
    assert by_id[runs[0]]["progress_done"] == 7


def test_points_downsamples_keeping_every_extreme(api, runs) -> None:
    run_id = runs[0]
    values = [float((s * 7919) % 1000) for s in range(5000)]
    values[1234], values[4321] = 5000.0, -5000.0  # one spike each way
    with session_factory(api.settings.sqlalchemy_url)() as session:
        metrics.write_points(
            session, run_id, [(s, "eval/return_mean", v) for s, v in enumerate(values)]
        )
        session.commit()
    body = api.call(
        "GET", f"/runs/{run_id}/metrics", params={"points": 100, "keys": "eval/*"}
    ).json()
    series = body["series"][0]
    assert series["downsampled"] and len(series["steps"]) == 100
    assert max(series["maxs"]) == 5000.0 and min(series["mins"]) == -5000.0
    assert series["steps"][-1] == 4999 and body["last_step"] == 4999
    assert series["values"][0] == pytest.approx(sum(values[:50]) / 50)
    old_name = api.call(
        "GET", f"/runs/{run_id}/metrics", params={"max_points": 100}
    ).json()
    assert old_name["series"] == body["series"]
    whole = api.call("GET", f"/runs/{run_id}/metrics", params={"points": 5000}).json()
    assert whole["series"][0]["values"] == values
    assert not whole["series"][0]["downsampled"]
    refused = api.call("GET", f"/runs/{run_id}/metrics", params={"points": 1})
    assert refused.status_code == 422


def _write(api, run_id: int, steps: range, value: float) -> None:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        points = [(s, "eval/return_mean", value) for s in steps]
        metrics.write_points(session, run_id, points)
        session.commit()


def test_points_are_stored_exactly_and_rewritten(api, runs) -> None:
    """Every float comes back bit for bit (NumPy scalars too), non-finite
    ones are dropped, and a step written again keeps its last value."""
    import numpy as np

    values = [1e-300, -2.5, 1 / 3, 1.7976931348623157e308, np.float32(0.1), 7]
    points = [(np.int64(i), "v", v) for i, v in enumerate(values)]
    points += [(len(values), "v", float("nan")), (len(values), "v", float("inf"))]
    with session_factory(api.settings.sqlalchemy_url)() as session:
        assert metrics.write_points(session, runs[0], points) == len(values)
        metrics.write_points(session, runs[0], [(1, "v", 4.25)])
        session.commit()
        (series,) = metrics.read_series(session, runs[0], ["v"], None, 100)
    assert series.steps == list(range(len(values)))
    assert series.values == [float(v) for v in values[:1]] + [4.25] + [
        float(v) for v in values[2:]
    ]


def _set(api, run_id: int, **fields) -> None:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        run = session.get(Run, run_id)
        for name, value in fields.items():
            setattr(run, name, value)
        session.commit()


def test_series_are_remembered_only_while_a_run_is_finished(api, runs) -> None:
    run_id = runs[0]
    path = f"/runs/{run_id}/metrics"

    def values() -> list[float]:
        return api.call("GET", path, params={"keys": "eval/*"}).json()["series"][0][
            "values"
        ]

    _write(api, run_id, range(3), 1.0)
    assert values() == [1.0] * 3  # pending: read every time
    _write(api, run_id, range(3, 4), 2.0)
    assert values() == [1.0] * 3 + [2.0]
    _set(api, run_id, status="succeeded")
    first = values()
    _write(api, run_id, range(4, 5), 3.0)  # a write the finished run never makes
    assert values() == first  # answered from memory
    _set(api, run_id, status="running", attempt=2)  # retried
    assert values() == [*first, 3.0]
    _set(api, run_id, status="succeeded")
    assert values() == [*first, 3.0]
    _set(api, run_id, status="lost")
    _write(api, run_id, range(5, 6), 4.0)  # a late worker's write
    assert values()[-1] == 4.0


def test_series_answer_304_to_their_etag(api, runs) -> None:
    _write(api, runs[0], range(10), 1.0)
    path = f"/runs/{runs[0]}/metrics"
    tag = api.call("GET", path).headers["etag"]
    again = api.call("GET", path, headers={"If-None-Match": tag})
    assert again.status_code == 304 and again.content == b""
    _write(api, runs[0], range(10, 11), 2.0)
    changed = api.call("GET", path, headers={"If-None-Match": tag})
    assert changed.status_code == 200 and changed.json()["last_step"] == 10
    alpha = api.call("GET", f"/runs/{runs[0]}/alpha")
    assert alpha.json()["series"] == [] and alpha.headers["etag"]


def test_a_run_its_rollouts_and_its_log_answer_304_to_their_etag(api, runs) -> None:
    """The run page's other reads carry an ETag too, and the answer is what
    the response model says (a labeler's run without server paths)."""
    for path in (
        f"/runs/{runs[0]}",
        f"/runs/{runs[0]}/rollouts",
        f"/runs/{runs[0]}/log",
    ):
        first = api.call("GET", path, "labeler")
        assert first.status_code == 200 and first.headers["etag"], path
        again = api.call(
            "GET", path, "labeler", headers={"If-None-Match": first.headers["etag"]}
        )
        assert again.status_code == 304 and again.content == b"", path
    answer = api.call("GET", f"/runs/{runs[0]}", "labeler")
    run, tag = answer.json(), answer.headers["etag"]
    assert run["tags"] == ["a", "b"] and run["config"]["seed"] == 3
    assert "dataset" not in run["config"]
    assert api.call("GET", f"/runs/{runs[0]}/rollouts").json() == []
    log = api.call("GET", f"/runs/{runs[0]}/log").json()
    assert log == {"run_id": runs[0], "size": 0, "truncated": False, "text": ""}
    with session_factory(api.settings.sqlalchemy_url)() as session:
        session.get(Run, runs[0]).progress_done = 7
        session.commit()
    changed = api.call(
        "GET",
        f"/runs/{runs[0]}",
        "labeler",
        headers={"If-None-Match": tag},
    )
    assert changed.status_code == 200 and changed.json()["progress_done"] == 7


def _answers(api, run_id: int) -> list[tuple[str, str]]:
    with session_factory(api.settings.sqlalchemy_url)() as session:
        rows = session.execute(
            select(SeriesAnswer.query, SeriesAnswer.version).where(
                SeriesAnswer.run_id == run_id
            )
        )
        return sorted(tuple(r) for r in rows)


def test_a_finished_runs_answers_are_shared_by_every_api_process(api, runs) -> None:
    run_id = runs[0]
    path = f"/api/v1/runs/{run_id}/metrics"
    other = TestClient(create_app(api.settings))  # a second API process
    auth = {"Authorization": f"Bearer {api.tokens['labeler']}"}

    def values(client) -> list[float]:
        body = client.get(path, params={"keys": "eval/*"}, headers=auth).json()
        return body["series"][0]["values"]

    _write(api, run_id, range(3), 1.0)
    _set(api, run_id, status="succeeded", finished_at=utcnow())
    assert values(api.client) == [1.0] * 3
    assert _answers(api, run_id) == []  # just finished: a late write may come
    _set(api, run_id, finished_at=utcnow() - timedelta(hours=1))
    assert values(api.client) == [1.0] * 3
    (kept,) = _answers(api, run_id)
    _write(api, run_id, range(3, 4), 2.0)  # a write the finished run never makes
    assert values(other) == [1.0] * 3  # the first process's answer
    _set(api, run_id, status="running", attempt=2)  # retried
    assert values(other) == [1.0] * 3 + [2.0]
    _set(api, run_id, status="succeeded", finished_at=utcnow() - timedelta(hours=1))
    assert values(other) == [1.0] * 3 + [2.0]
    (replaced,) = _answers(api, run_id)  # the first attempt's answer is gone
    assert replaced[0] == kept[0] and replaced[1] != kept[1]
    assert api.call("DELETE", f"/runs/{run_id}", "admin").status_code == 204
    assert _answers(api, run_id) == []


def _autocommit(dbapi_connection) -> bool:
    """Whether a DBAPI connection (sqlite3 or psycopg) commits each statement."""
    if isinstance(dbapi_connection, sqlite3.Connection):
        return dbapi_connection.isolation_level is None
    return bool(dbapi_connection.autocommit)


def test_reads_run_outside_a_transaction_and_writes_inside_one(api, runs) -> None:
    """A GET's statements run in autocommit (no BEGIN and ROLLBACK around a
    read), a write's in one transaction; the pool hands writes a connection
    that is not in autocommit, whatever a read left it in."""
    seen: list[tuple[str, bool]] = []

    def record(conn, _cursor, statement, *_args) -> None:
        auto = _autocommit(conn.connection.dbapi_connection)
        seen.append((statement.split()[0].upper(), auto))

    engine = get_engine(api.settings.sqlalchemy_url, requests=True)
    event.listen(engine, "before_cursor_execute", record)
    try:
        assert api.call("GET", f"/runs/{runs[0]}").status_code == 200
        reads, seen[:] = list(seen), []
        assert reads and all(auto for _, auto in reads)
        note = {"notes": "kept"}
        put = api.call("PUT", f"/runs/{runs[0]}/notes", "admin", json=note)
        assert put.status_code == 200, put.text
        writes = list(seen)
        assert any(kind == "UPDATE" for kind, _ in writes)
        assert not any(auto for _, auto in writes)
    finally:
        event.remove(engine, "before_cursor_execute", record)
    assert api.call("GET", f"/runs/{runs[0]}").json()["notes"] == "kept"
