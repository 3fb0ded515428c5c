"""One poll loop per streamed run and API process, shared by all its streams.

A hundred people watching one run used to cost a hundred poll loops, each
reading the run, its token, its keys and its new points every
``PCAIL_SSE_POLL_S``. Now the first stream of a run starts a :class:`Feed`
that, at each tick, reads the run once, checks each distinct token of its
streams once, and reads the points after its cursor (the last step it
delivered) once; every stream gets the same :class:`Tick` on its queue and
keeps what is newer than its own cursors. The feed stops with its last
stream.

No point is lost between a stream's own first read (everything after its
``since``) and the ticks: the stream joins the feed before that read, and
the first tick it gets starts at a cursor read no later than it.

:func:`stream_run_events` is one stream's loop: its first read, then the feed's
ticks, each trimmed by its :class:`StreamCursor` to what it has not sent.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections.abc import AsyncIterator
from dataclasses import dataclass, field

from fastapi import Request
from fastapi.concurrency import run_in_threadpool
from fastapi.sse import ServerSentEvent
from sqlalchemy import func, select

from pcail_service import blind, metrics
from pcail_service.crud import lookup_user
from pcail_service.db import session_factory
from pcail_service.models import TERMINAL, Metric, Run, RunMetricKey
from pcail_service.schemas.runs import MetricSeries, RunMetrics, RunPublic
from pcail_service.settings import Settings
from pcail_service.streams import StreamCaller, StreamSlots

log = logging.getLogger(__name__)


@dataclass
class Tick:
    """What one poll of a run found: the run (None: deleted), new points, and
    which of the streams' tokens it found no longer valid (a stream that
    joined during the poll was not checked: it is not among them)."""

    run: RunPublic | None
    series: list[MetricSeries]
    invalid_tokens: frozenset[str]


@dataclass
class Feed:
    """The shared poll loop of one run."""

    run_id: int
    queues: dict[asyncio.Queue[Tick], str] = field(default_factory=dict)
    """Each stream's queue and its token."""
    cursor: int | None = None
    task: asyncio.Task[None] | None = None


class RunFeeds:
    """The feeds of one API process."""

    def __init__(self, url: str, poll_s: float) -> None:
        self.factory = session_factory(url)
        self.poll_s = poll_s
        self.feeds: dict[int, Feed] = {}

    @contextlib.asynccontextmanager
    async def subscribe(self, run_id: int, token: str) -> AsyncIterator[asyncio.Queue]:
        """A queue of the run's ticks while the ``async with`` lasts."""
        feed = self.feeds.get(run_id)
        if feed is None:
            feed = self.feeds[run_id] = Feed(run_id)
            feed.cursor = await run_in_threadpool(self._last_step, run_id)
            feed.task = asyncio.create_task(self._loop(feed))
        queue: asyncio.Queue[Tick] = asyncio.Queue(maxsize=100)
        feed.queues[queue] = token
        try:
            yield queue
        finally:
            feed.queues.pop(queue, None)
            if not feed.queues and self.feeds.get(run_id) is feed:
                del self.feeds[run_id]
                if feed.task is not None:
                    feed.task.cancel()

    def _last_step(self, run_id: int) -> int | None:
        """The newest step of any of the run's keys (one index seek per key)."""
        newest = (
            select(func.max(Metric.step))
            .where(Metric.run_id == run_id, Metric.key_id == RunMetricKey.key_id)
            .scalar_subquery()
        )
        with self.factory() as session:
            steps = session.scalars(
                select(newest).where(RunMetricKey.run_id == run_id)
            ).all()
        return max((s for s in steps if s is not None), default=None)

    async def _loop(self, feed: Feed) -> None:
        while feed.queues:
            await asyncio.sleep(self.poll_s)
            try:
                tick = await run_in_threadpool(
                    self._poll, feed, frozenset(feed.queues.values())
                )
            except Exception:  # a database hiccup: try again next tick
                log.exception("event feed of run %s failed", feed.run_id)
                continue
            for queue in list(feed.queues):
                if queue.full():  # a stalled reader: drop its oldest tick
                    queue.get_nowait()
                queue.put_nowait(tick)

    def _poll(self, feed: Feed, tokens: frozenset[str]) -> Tick:
        with self.factory() as session:
            run = session.get(Run, feed.run_id)
            invalid = frozenset(t for t in tokens if lookup_user(session, t) is None)
            if run is None:
                return Tick(None, [], invalid)
            keys = metrics.run_keys(session, feed.run_id)
            series = metrics.read_series(
                session, feed.run_id, keys, feed.cursor, 100_000
            )
            public = RunPublic.model_validate(run)
        found = [s for s in series if s.steps]
        if found:
            feed.cursor = max(s.steps[-1] for s in found)
        return Tick(public, found, invalid)


@dataclass(frozen=True)
class HeldSlot:
    """A stream's caller and the lease of the stream slot it holds."""

    caller: StreamCaller
    lease: int


async def stream_run_events(
    request: Request,
    settings: Settings,
    run_id: int,
    since: int | None,
    slot: HeldSlot,
    slots: StreamSlots,
    feeds: RunFeeds,
) -> AsyncIterator[ServerSentEvent]:
    """A run's server-sent events: ``status`` on each change, ``metrics`` with
    new points, until the run ends, its token does or the client leaves.

    The slot's lease is renewed every third of its lifetime.
    """
    poll = StreamCursor(settings, run_id, since, slot.caller)
    renewed = time.monotonic()
    async with feeds.subscribe(run_id, slot.caller.token) as ticks:
        run, batch = await run_in_threadpool(poll.step)
        while True:
            if run is not None:
                yield ServerSentEvent(event="status", data=run)
            if batch is not None:
                yield ServerSentEvent(event="metrics", data=batch)
            if poll.finished or await request.is_disconnected():
                return
            if time.monotonic() - renewed > slots.leases.ttl_s / 3:
                await run_in_threadpool(slots.renew, [slot.lease])
                renewed = time.monotonic()
            try:
                tick = await asyncio.wait_for(ticks.get(), 1 + 4 * settings.sse_poll_s)
            except TimeoutError:
                run, batch = None, None
                continue
            run, batch = poll.take(tick)


class StreamCursor:
    """What an event stream has sent so far, and the next things to send."""

    def __init__(
        self, settings: Settings, run_id: int, since: int | None, caller: StreamCaller
    ) -> None:
        self.factory = session_factory(settings.sqlalchemy_url)
        self.caller = caller
        self.run_id = run_id
        self.since = since
        self.cursors: dict[str, int] = {}
        self.status: str | None = None
        self.finished = False

    def step(self) -> tuple[RunPublic | None, RunMetrics | None]:
        """The stream's first read: the run and every point after ``since``."""
        with self.factory() as session:
            run = session.get(Run, self.run_id)
            if run is None or lookup_user(session, self.caller.token) is None:
                self.finished = True
                return None, None
            keys = metrics.run_keys(session, self.run_id)
            found = metrics.read_series(session, self.run_id, keys, self.since, 100_000)
            return self._news(RunPublic.model_validate(run), found)

    def take(self, tick: Tick) -> tuple[RunPublic | None, RunMetrics | None]:
        """What a feed's tick adds for this stream (it ends if its token did)."""
        if tick.run is None or self.caller.token in tick.invalid_tokens:
            self.finished = True
            return None, None
        return self._news(tick.run, tick.series)

    def _news(
        self, run: RunPublic, found: list[MetricSeries]
    ) -> tuple[RunPublic | None, RunMetrics | None]:
        changed = run.status != self.status
        self.status = run.status
        self.finished = run.status in TERMINAL
        series = []
        for one in found:
            cursor = self.cursors.get(one.key, self.since)
            kept = [i for i, s in enumerate(one.steps) if cursor is None or s > cursor]
            if kept:
                steps = [one.steps[i] for i in kept]
                values = [one.values[i] for i in kept]
                self.cursors[one.key] = steps[-1]
                series.append(MetricSeries(key=one.key, steps=steps, values=values))
        last = max((s.steps[-1] for s in series), default=None)
        batch = RunMetrics(run_id=self.run_id, series=series, last_step=last)
        shown = None
        if changed:
            shown = run.model_copy()
            if self.caller.blind:
                shown.config = blind.without_paths(shown.config)
        return shown, batch if series else None
