"""The Celery application both sides share, and the queue client of the API.

The API only *sends* tasks by name (:data:`TRAIN_TASK`); the task body lives
in ``workers`` and is never imported here. Settings follow docs/architecture.md
for long jobs: late acks, requeue when a worker process dies, one message
prefetched per process, JSON only, no result backend, and a visibility
timeout (Redis) longer than the longest run.
"""

from __future__ import annotations

from typing import Any

from celery import Celery

from pcail_service.settings import Settings

TRAIN_TASK = "pcail.train_run"
"""The explicit name of the training task (``pcail_workers.tasks.train_run``)."""


def broker_options(settings: Settings) -> tuple[str, dict[str, Any]]:
    """The broker URL and transport options the settings describe.

    Args:
        settings: Service settings; an empty ``broker_url`` means kombu's
            filesystem transport under ``data_dir/broker`` (no server).

    Returns:
        ``(url, transport_options)``.
    """
    if settings.broker_url:
        return settings.broker_url, {
            "visibility_timeout": settings.visibility_timeout_s
        }
    folder = settings.broker_dir
    for sub in ("queue", "control", "processed"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    return "filesystem://", {
        "data_folder_in": str(folder / "queue"),
        "data_folder_out": str(folder / "queue"),
        "control_folder": str(folder / "control"),
        "processed_folder": str(folder / "processed"),
        "polling_interval": settings.broker_poll_s,
    }


def make_celery(settings: Settings) -> Celery:
    """A Celery app configured for long training jobs."""
    url, options = broker_options(settings)
    app = Celery("pcail", broker=url, set_as_current=False)
    app.conf.update(
        broker_transport_options=options,
        broker_connection_retry_on_startup=True,
        task_serializer="json",
        accept_content=["json"],
        result_serializer="json",
        result_backend=None,
        task_ignore_result=True,
        task_acks_late=True,
        task_reject_on_worker_lost=True,
        task_default_queue=settings.task_queue,
        task_routes={TRAIN_TASK: {"queue": settings.task_queue}},
        worker_prefetch_multiplier=1,
        worker_max_tasks_per_child=1,
        worker_hijack_root_logger=False,
        worker_send_task_events=False,
        task_track_started=False,
        broker_heartbeat=0,
        timezone="UTC",
    )
    return app


class RunQueue:
    """The API's side of the queue: sends run ids by task name, nothing more."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.celery = make_celery(settings)

    def enqueue(self, run_id: int, attempt: int) -> None:
        """Queue one attempt of a run; call only after its row is committed."""
        self.celery.send_task(
            TRAIN_TASK, args=[run_id, attempt], queue=self.settings.task_queue
        )

    def check(self) -> str:
        """``"ok"`` when the broker accepts a connection, else the error."""
        try:
            with self.celery.connection_for_write() as conn:
                conn.ensure_connection(max_retries=1, timeout=2)
        except Exception as exc:  # any failure to connect is the answer
            return f"error: {exc}"
        return "ok"
