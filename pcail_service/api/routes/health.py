"""Service health: database, broker and workers (no token needed)."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta

from fastapi import APIRouter, Response, status
from sqlalchemy import text

from pcail_service import crud
from pcail_service.deps import QueueDep, SessionDep, SettingsDep
from pcail_service.schemas.meta import Health, WorkerPublic

router = APIRouter(prefix="/health", tags=["health"])


@router.get("", response_model=Health)
def health(
    queue: QueueDep, response: Response, session: SessionDep, settings: SettingsDep
) -> Health:
    """``ok`` when database and broker answer and a worker is alive; else 503.

    A worker is alive when its heartbeat is younger than
    ``PCAIL_HEARTBEAT_TIMEOUT_S``; with none, runs would wait forever.
    """
    try:
        session.execute(text("SELECT 1"))
        database = "ok"
        rows = crud.workers(session)
    except Exception as exc:  # any database failure is reported, not raised
        database, rows = f"error: {exc}", []
    broker = queue.check()
    fresh = datetime.now(UTC) - timedelta(seconds=settings.heartbeat_timeout_s)
    workers = [
        WorkerPublic(
            hostname=w.hostname,
            started_at=w.started_at,
            heartbeat_at=w.heartbeat_at,
            run_id=w.run_id,
            alive=w.heartbeat_at >= fresh,
        )
        for w in rows
    ]
    ok = database == "ok" and broker == "ok" and any(w.alive for w in workers)
    if not ok:
        response.status_code = status.HTTP_503_SERVICE_UNAVAILABLE
    return Health(
        status="ok" if ok else "degraded",
        database=database,
        broker=broker,
        workers=workers,
    )
