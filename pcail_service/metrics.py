"""Metric points in and out: batched upserts, incremental and downsampled reads."""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Iterable, Sequence
from typing import Any

from sqlalchemy import Connection, Executable, func, select, text
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.orm import Session

from pcail_service.models import Metric, MetricKey, RunMetricKey
from pcail_service.schemas.runs import MetricSeries

_PG_UPSERT = text(
    "INSERT INTO metrics (run_id, key_id, step, value) "
    "SELECT :run, * FROM unnest(CAST(:keys AS integer[]), CAST(:steps AS integer[]), "
    "CAST(:values AS double precision[])) "
    "ON CONFLICT (run_id, key_id, step) DO UPDATE SET value = EXCLUDED.value"
)
"""PostgreSQL upsert of a whole batch as three arrays (sent as array literals,
:func:`_pg_array`): one statement, no row loop."""
_SQLITE_UPSERT = (
    "INSERT INTO metrics (run_id, key_id, step, value) VALUES (?, ?, ?, ?) "
    "ON CONFLICT (run_id, key_id, step) DO UPDATE SET value = excluded.value"
)
"""SQLite upsert of one point, run by the driver's executemany over plain tuples
(SQLAlchemy's per-row parameter handling cost most of the time)."""

Point = tuple[int, str, float]
"""``(step, key, value)``."""


def _url(session: Session) -> str:
    return str(session.get_bind().engine.url)


def _insert(session: Session, table: type) -> postgresql.Insert | sqlite.Insert:
    dialect = session.get_bind().dialect.name
    module = postgresql if dialect == "postgresql" else sqlite
    return module.insert(table)


_known: dict[str, dict[str, int]] = {}
"""Key ids already seen, per database URL (keys are never deleted or renamed)."""


def intern_keys(session: Session, names: Iterable[str]) -> dict[str, int]:
    """The ids of metric names, adding the new ones."""
    known = _known.setdefault(_url(session), {})
    wanted = set(names)
    missing = sorted(wanted - known.keys())
    if missing:
        stmt = _insert(session, MetricKey).on_conflict_do_nothing(
            index_elements=["name"]
        )
        session.execute(stmt, [{"name": n} for n in missing])
    return _key_ids(session, wanted)


def _key_ids(session: Session, names: Iterable[str]) -> dict[str, int]:
    """The ids of the names that exist, from this process's memory where it
    has them (a key is never deleted or renamed; a name not found is asked
    for again next time): a series read or stream poll skips the lookup."""
    known = _known.setdefault(_url(session), {})
    wanted = list(dict.fromkeys(names))
    missing = [n for n in wanted if n not in known]
    if missing:
        rows = session.connection().execute(
            select(MetricKey.name, MetricKey.id).where(MetricKey.name.in_(missing))
        )
        known.update(dict(rows.all()))
    return {n: known[n] for n in wanted if n in known}


def _link_keys(session: Session, run_id: int, key_ids: Iterable[int]) -> None:
    """Link the keys to the run (idempotent, one statement per write).

    Not cached per run id: SQLite gives a deleted run's id to the next run,
    and a cache would leave that run's keys unlinked (its metrics unlisted).
    """
    ids = sorted(set(key_ids))
    if ids:
        stmt = _insert(session, RunMetricKey).on_conflict_do_nothing()
        session.execute(stmt, [{"run_id": run_id, "key_id": k} for k in ids])


def finite_keys(points: Iterable[Point]) -> set[str]:
    """The keys of the points that :func:`write_points` writes (finite values)."""
    return {key for _, key, value in points if math.isfinite(value)}


def write_points(
    session: Session, run_id: int, points: Sequence[Point], *, link: bool = True
) -> int:
    """Upsert points of one run (a resumed run rewrites steps it had).

    SQLite gets one driver-level executemany of tuples; PostgreSQL one
    statement over arrays.

    Non-finite values are dropped: neither JSON nor SQLite can carry them.
    Steps and values are stored as Python ints and floats (NumPy scalars too).

    Args:
        session: The session whose transaction writes them.
        run_id: The run.
        points: ``(step, key, value)`` triples.
        link: Record the keys as the run's (``run_metric_keys``). A writer
            that already linked every key of ``points`` to this run in a
            committed transaction passes False and saves a statement (the
            worker's reporter after its first iteration: a fifth of
            PostgreSQL's time per iteration-sized batch).

    Returns:
        The number of points written.
    """
    finite = [p for p in points if math.isfinite(p[2])]
    if not finite:
        return 0
    ids = intern_keys(session, {p[1] for p in finite})
    if link:
        _link_keys(session, run_id, ids.values())
    # last wins; plain ints and floats (SQLite's driver stores NumPy scalars as blobs)
    rows = {(ids[key], int(step)): float(value) for step, key, value in finite}
    if session.get_bind().dialect.name == "postgresql":
        session.execute(
            _PG_UPSERT,
            {
                "run": run_id,
                "keys": _pg_array(k for k, _ in rows),
                "steps": _pg_array(s for _, s in rows),
                "values": _pg_array(rows.values()),
            },
        )
    else:
        session.connection().exec_driver_sql(
            _SQLITE_UPSERT, [(run_id, k, s, v) for (k, s), v in rows.items()]
        )
    return len(rows)


def _pg_array(numbers: Iterable[int | float]) -> str:
    """A PostgreSQL array literal of finite Python ints or floats
    (``{1,2.5}``), made in one ``join``: psycopg adapts a list element by
    element (a third of an iteration-sized write's time, 520 points).
    ``repr`` of a float round-trips."""
    return "{" + ",".join(map(repr, numbers)) + "}"


def run_keys(session: Session, run_id: int) -> list[str]:
    """The names of every metric a run has points for."""
    stmt = (
        select(MetricKey.name)
        .join(RunMetricKey, RunMetricKey.key_id == MetricKey.id)
        .where(RunMetricKey.run_id == run_id)
        .order_by(MetricKey.name)
    )
    return list(session.scalars(stmt))


def resolve_keys(session: Session, run_id: int, patterns: Sequence[str]) -> list[str]:
    """Names matching ``patterns`` (``schedule/*`` is a prefix); all when empty."""
    known = run_keys(session, run_id)
    if not patterns:
        return known
    picked: list[str] = []
    for pattern in patterns:
        if pattern.endswith("*"):
            picked += [k for k in known if k.startswith(pattern[:-1])]
        elif pattern in known:
            picked.append(pattern)
    return list(dict.fromkeys(picked))


def read_series(
    session: Session,
    run_id: int,
    keys: Sequence[str],
    since: int | None,
    max_points: int,
) -> list[MetricSeries]:
    """Each key's points with ``step > since``, at most ``max_points`` per key.

    Short series come back whole from one query; a longer one is cut into
    equal step buckets inside the database, each giving its last step, mean,
    minimum and maximum. Rows are read as plain tuples (SQLAlchemy Core): the
    ORM's per-row processing cost as much as the query.
    """
    db = session.connection()
    ids = _key_ids(session, keys)
    where = [Metric.run_id == run_id, Metric.key_id.in_(ids.values())]
    if since is not None:
        where.append(Metric.step > since)
    spans = {
        key_id: (count, first, last)
        for key_id, count, first, last in db.execute(
            select(
                Metric.key_id,
                func.count(),
                func.min(Metric.step),
                func.max(Metric.step),
            )
            .where(*where)
            .group_by(Metric.key_id)
        )
    }
    short = [k for k, (count, _, _) in spans.items() if count <= max_points]
    whole: dict[int, tuple[list[int], list[float]]] = {}
    if short:
        rows = _driver_rows(
            db,
            select(Metric.key_id, Metric.step, Metric.value)
            .where(*where[:1], Metric.key_id.in_(short), *where[2:])
            .order_by(Metric.key_id, Metric.step),
        )
        for key_id, points in itertools.groupby(rows, key=operator.itemgetter(0)):
            _, key_steps, key_values = zip(*points, strict=True)
            whole[key_id] = (list(key_steps), list(key_values))
    out = []
    for key in keys:
        key_id = ids.get(key, -1)
        if key_id in whole:
            steps, values = whole[key_id]
            out.append(MetricSeries(key=key, steps=steps, values=values))
        elif key_id in spans:
            out.append(
                _downsampled(
                    session, run_id, key, key_id, since, spans[key_id], max_points
                )
            )
        else:
            out.append(MetricSeries(key=key, steps=[], values=[]))
    return out


def _driver_rows(db: Connection, stmt: Executable) -> list[tuple[Any, ...]]:
    """The rows of ``stmt`` as the driver's own tuples, fetched from its cursor:
    SQLAlchemy's rows cost more than the query itself (a 6,000-point series:
    8-9 ms read through them, 3-4 ms from the cursor, SQLite)."""
    result = db.execute(stmt)
    try:
        return list(result.cursor.fetchall())
    finally:
        result.close()


def _downsampled(
    session: Session,
    run_id: int,
    key: str,
    key_id: int,
    since: int | None,
    span: tuple[int, int, int],
    max_points: int,
) -> MetricSeries:
    _, first, last = span
    width = math.ceil((last - first + 1) / max_points)
    bucket = (Metric.step - first) // width
    where = [Metric.run_id == run_id, Metric.key_id == key_id]
    if since is not None:
        where.append(Metric.step > since)
    stmt = (
        select(
            func.max(Metric.step),
            func.avg(Metric.value),
            func.min(Metric.value),
            func.max(Metric.value),
        )
        .where(*where)
        .group_by(bucket)
        .order_by(bucket)
    )
    rows = _driver_rows(session.connection(), stmt)
    return MetricSeries(
        key=key,
        steps=[r[0] for r in rows],
        values=[float(r[1]) for r in rows],
        mins=[r[2] for r in rows],
        maxs=[r[3] for r in rows],
        downsampled=True,
    )
