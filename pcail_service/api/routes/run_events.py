"""A run's server-sent event stream (its loop: :mod:`pcail_service.run_feed`)."""

from __future__ import annotations

from collections.abc import AsyncIterator
from typing import Annotated

from fastapi import APIRouter, Depends, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.sse import EventSourceResponse, ServerSentEvent

from pcail_service.api.routes.run_metrics import Since
from pcail_service.db import session_factory
from pcail_service.deps import (
    Id,
    RunFeedsDep,
    SettingsDep,
    StreamCallerDep,
    StreamSlotsDep,
    run_or_404,
)
from pcail_service.run_feed import HeldSlot, stream_run_events

router = APIRouter(prefix="/runs", tags=["runs"])


async def _stream_slot(
    slots: StreamSlotsDep, caller: StreamCallerDep
) -> AsyncIterator[HeldSlot]:
    """One of the caller's stream slots, held until the stream ends (429 if none)."""
    lease = await run_in_threadpool(slots.take, caller.user_id)
    try:
        yield HeldSlot(caller, lease)
    finally:
        await run_in_threadpool(slots.give_back, lease)


def _existing_run_id(run_id: Id, settings: SettingsDep, _: StreamCallerDep) -> int:
    """A run id the caller may stream (checked in a short session, after the
    token, before the stream starts)."""
    with session_factory(settings.sqlalchemy_url)() as session:
        return run_or_404(session, run_id).id


@router.get(
    "/{run_id}/events",
    response_class=EventSourceResponse,
    responses={429: {"description": "The caller has too many streams open."}},
)
async def run_events(
    run_id: Annotated[int, Depends(_existing_run_id)],
    slot: Annotated[HeldSlot, Depends(_stream_slot)],
    request: Request,
    settings: SettingsDep,
    slots: StreamSlotsDep,
    feeds: RunFeedsDep,
    since: Since = None,
) -> AsyncIterator[ServerSentEvent]:
    """Server-sent events: ``status`` on each change, ``metrics`` with new points.

    The stream ends after the run reaches a final status, and as soon as its
    token stops being valid (revoked, signed out, user deactivated). Browsers
    pass the token as ``?access_token=`` (EventSource sends no headers) or
    use the session cookie. A user has at most ``PCAIL_SSE_STREAMS_PER_USER``
    streams open across every API process (429 beyond). After its first
    read (everything after ``since``), a stream takes the run's shared feed
    (pcail_service.run_feed: one poll per run and process, whatever the number of
    streams); no database connection is held between polls.
    """
    events = stream_run_events(request, settings, run_id, since, slot, slots, feeds)
    async for event in events:
        yield event
