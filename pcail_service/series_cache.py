"""A memory of finished runs' series answers, as encoded JSON (one per app,
so per API process: ``app.state.series``).

A run that succeeded, failed, errored or was cancelled writes no more
points, so the answer to one query (keys, ``since``, ``points``) on one
attempt of it stays right; the run page and Compare ask for the same few
answers again and again. A ``lost`` run is never remembered: its worker may
only be late. Entries are keyed by the run's id, attempt, status and finish
time (a retried or resumed run gets a new key), live at most ``ttl_s``
seconds (a late write racing the run's end is seen within that time) and are
dropped oldest-used first beyond ``max_bytes``.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Hashable

from pcail_service.models import TERMINAL, Run, RunStatus

FINAL = TERMINAL - {RunStatus.lost}
"""Statuses after which a run's series no longer change."""


class SeriesCache:
    """Encoded answers by key, bounded in bytes and age; safe across threads."""

    def __init__(self, max_bytes: int = 64 << 20, ttl_s: float = 300.0) -> None:
        self.max_bytes = max_bytes
        self.ttl_s = ttl_s
        self._entries: OrderedDict[Hashable, tuple[float, bytes]] = OrderedDict()
        self._bytes = 0
        self._lock = threading.Lock()

    def answer(self, run: Run, query: Hashable, encode: Callable[[], bytes]) -> bytes:
        """``encode()``'s bytes for ``query`` on ``run``, remembered while the
        run is finished; a run still going is encoded every time."""
        if run.status not in FINAL:
            return encode()
        key = (run.id, run.attempt, run.status, run.finished_at, query)
        now = time.monotonic()
        with self._lock:
            hit = self._entries.get(key)
            if hit is not None and now - hit[0] < self.ttl_s:
                self._entries.move_to_end(key)
                return hit[1]
        body = encode()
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
