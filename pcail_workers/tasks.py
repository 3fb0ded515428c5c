"""The thin Celery task: hand the run id to :func:`pcail_workers.execution.execute`."""

from __future__ import annotations

from celery import Task

from pcail_service.queue import TRAIN_TASK
from pcail_workers.celery_app import app, settings
from pcail_workers.execution import execute


@app.task(
    name=TRAIN_TASK,
    bind=True,
    acks_late=True,
    reject_on_worker_lost=True,
    autoretry_for=(),
    max_retries=0,
    ignore_result=True,
)
def train_run(self: Task, run_id: int, attempt: int) -> str:
    """Run one attempt of a run (a stale or repeated message is skipped)."""
    return execute(settings, run_id, attempt, self.request.hostname or "worker")
