"""A memory of finished runs' series answers, as encoded JSON (one per app,
so per API process: ``app.state.series``), backed by the database's
``series_answers`` so that every process shares what one has answered.

A run that succeeded, failed, errored or was cancelled writes no more
points, so the answer to one query (keys, ``since``, ``points``) on one
attempt of it stays right; the run page and Compare ask for the same few
answers again and again. A ``lost`` run is never remembered: its worker may
only be late. Entries are keyed by the run's id, attempt, status and finish
time (a retried or resumed run gets a new key), live at most ``ttl_s``
seconds in memory (a late write racing the run's end is seen within that
time) and are dropped oldest-used first beyond ``max_bytes``. The database
keeps only the answers of runs that finished more than ``share_after_s``
ago (by then no late write can come), one row per run and query, replaced
when the run's attempt or finish time changes and deleted with the run.
"""

from __future__ import annotations

import hashlib
import logging
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Hashable
from datetime import UTC, datetime

from sqlalchemy import delete, select
from sqlalchemy.exc import SQLAlchemyError
from sqlalchemy.orm import Session

from pcail_service.models import TERMINAL, Run, RunStatus, SeriesAnswer

log = logging.getLogger(__name__)

FINAL = TERMINAL - {RunStatus.lost}
"""Statuses after which a run's series no longer change."""


class SeriesCache:
    """Encoded answers by key, bounded in bytes and age; safe across threads."""

    def __init__(
        self,
        max_bytes: int = 64 << 20,
        ttl_s: float = 300.0,
        share_after_s: float = 300.0,
        max_shared_bytes: int = 8 << 20,
    ) -> None:
        self.max_bytes = max_bytes
        self.ttl_s = ttl_s
        self.share_after_s = share_after_s
        self.max_shared_bytes = max_shared_bytes
        self._entries: OrderedDict[Hashable, tuple[float, bytes]] = OrderedDict()
        self._bytes = 0
        self._lock = threading.Lock()

    def answer(
        self,
        run: Run,
        query: Hashable,
        encode: Callable[[], bytes],
        session: Session | None = None,
    ) -> bytes:
        """``encode()``'s bytes for ``query`` on ``run``, remembered while the
        run is finished (with ``session``, also in the database once the run
        finished ``share_after_s`` ago); a run still going is encoded every
        time."""
        if run.status not in FINAL:
            return encode()
        key = (run.id, run.attempt, run.status, run.finished_at, query)
        now = time.monotonic()
        with self._lock:
            hit = self._entries.get(key)
            if hit is not None and now - hit[0] < self.ttl_s:
                self._entries.move_to_end(key)
                return hit[1]
        shared = session if session is not None and self._shareable(run) else None
        body = _read_shared(shared, run, query) if shared is not None else None
        if body is None:
            body = encode()
            if shared is not None and len(body) <= self.max_shared_bytes:
                _write_shared(shared, run, query, body)
        if len(body) <= self.max_bytes:
            with self._lock:
                self._drop(key)
                self._entries[key] = (now, body)
                self._bytes += len(body)
                while self._bytes > self.max_bytes:
                    self._drop(next(iter(self._entries)))
        return body

    def _drop(self, key: Hashable) -> None:
        old = self._entries.pop(key, None)
        if old is not None:
            self._bytes -= len(old[1])

    def _shareable(self, run: Run) -> bool:
        """Whether ``run`` ended long enough ago for its answers to be kept."""
        if run.finished_at is None:
            return False
        age = (datetime.now(UTC) - run.finished_at).total_seconds()
        return age > self.share_after_s


def _query_hash(query: Hashable) -> str:
    return hashlib.blake2b(repr(query).encode(), digest_size=16).hexdigest()


def _version(run: Run) -> str:
    finished = run.finished_at.isoformat() if run.finished_at else "-"
    return f"{run.attempt}/{finished}"


def _read_shared(session: Session, run: Run, query: Hashable) -> bytes | None:
    return session.scalar(
        select(SeriesAnswer.body).where(
            SeriesAnswer.run_id == run.id,
            SeriesAnswer.query == _query_hash(query),
            SeriesAnswer.version == _version(run),
        )
    )


def _write_shared(session: Session, run: Run, query: Hashable, body: bytes) -> None:
    """Keep ``body`` for every process, replacing the run's stale answers; a
    process that lost the race to write it, or a busy database, leaves the
    row as it is (it is a cache). The request's session reads in autocommit
    (a GET), so the delete and the insert commit one by one."""
    run_id, version, digest = run.id, _version(run), _query_hash(query)
    try:
        session.execute(
            delete(SeriesAnswer).where(
                SeriesAnswer.run_id == run_id,
                (SeriesAnswer.version != version) | (SeriesAnswer.query == digest),
            )
        )
        session.add(
            SeriesAnswer(run_id=run_id, query=digest, version=version, body=body)
        )
        session.commit()
    except SQLAlchemyError as exc:
        session.rollback()
        log.debug("series answer of run %d not kept: %s", run_id, exc)
