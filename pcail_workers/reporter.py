"""The worker's reporter: metrics to the database in batches, heartbeat, cancel.

``pcail.training.run`` calls ``on_metrics`` then ``on_progress`` at the end of
each iteration, before it writes a checkpoint. Points are buffered and the
whole iteration is written in one transaction at ``on_progress``, so every
checkpoint's metrics are in the database before the checkpoint exists (a
resumed run leaves no gap) and a reader polling with ``since`` never sees
half a step. A step with more than ``flush_points`` points is written early,
earlier steps only. A background thread writes the heartbeat and progress
and reads the cancel flag, which :meth:`should_stop` reports to the loop.
"""

from __future__ import annotations

import gzip
import json
import logging
import threading
import uuid
from collections.abc import Mapping
from typing import Any

import numpy as np
from sqlalchemy import select, update
from sqlalchemy.orm import Session, sessionmaker

from pcail.reporting import NullReporter
from pcail_service import metrics
from pcail_service.artifacts import ArtifactStore
from pcail_service.models import Rollout, Run, RunStatus, utcnow

log = logging.getLogger(__name__)


def _plain(value: Any) -> Any:
    if isinstance(value, np.ndarray | np.generic):
        return value.tolist()
    raise TypeError(f"cannot store {type(value).__name__} in a recording")


class DatabaseReporter(NullReporter):
    """Reports one attempt of one run into the service database."""

    def __init__(
        self,
        factory: sessionmaker[Session],
        store: ArtifactStore,
        run: Run,
        *,
        flush_points: int = 500,
        heartbeat_s: float = 5.0,
    ) -> None:
        self.factory = factory
        self.store = store
        self.run_id = run.id
        self.attempt = run.attempt
        self.prefix = run.out_prefix or f"runs/{run.id}"
        self.flush_points = flush_points
        self.heartbeat_s = heartbeat_s
        self.points_written = 0
        self._buffer: list[metrics.Point] = []
        self._linked: set[str] = set()
        """Keys this reporter has linked to the run in committed writes."""
        self._newest = -1
        self._done = run.progress_done
        self._rollouts = 0
        self._stop = threading.Event()
        self._closed = threading.Event()
        self._thread = threading.Thread(
            target=self._beat, name=f"heartbeat-{run.id}", daemon=True
        )

    # -- the Reporter protocol -------------------------------------------------
    def on_metrics(self, step: int, values: Mapping[str, float]) -> None:
        """Buffer one step's values (earlier steps are written if many wait)."""
        step = int(step)
        self._buffer.extend((step, k, float(v)) for k, v in values.items())
        self._newest = max(self._newest, step)
        if len(self._buffer) >= self.flush_points:
            self.flush(complete_only=True)

    def on_progress(self, done: int, total: int) -> None:
        """The iteration is complete: write its points and the progress together.

        Progress goes in the same transaction as the iteration's metrics, so
        the runs table never lags behind the charts (the heartbeat repeats it).
        Only ``done`` is stored: the run's ``progress_total`` was written when
        it was created, from the same config (``TrainConfig.progress_total``).
        """
        self._done = int(done)
        self.flush(complete_only=False, progress=self._done)

    def on_rollout(self, recording: Mapping[str, Any]) -> None:
        """Store a recorded episode as an artifact and index it."""
        self.flush(complete_only=False)
        self._rollouts += 1
        key = f"{self.prefix}/replays/{uuid.uuid4().hex}.json.gz"
        self.store.put_bytes(
            key, gzip.compress(json.dumps(dict(recording), default=_plain).encode())
        )
        scalars = {
            k: v.item() if isinstance(v, np.generic) else v
            for k, v in recording.items()
            if isinstance(v, int | float | str | bool | np.generic)
        }
        ret = scalars.get("return", scalars.get("ret"))
        length = scalars.get("length")
        with self.factory() as session, session.begin():
            session.add(
                Rollout(
                    run_id=self.run_id,
                    step=int(scalars.get("iteration", max(self._newest, 0))),
                    episode=int(scalars.get("episode", self._rollouts - 1)),
                    ret=float(ret) if isinstance(ret, int | float) else None,
                    length=int(length) if isinstance(length, int | float) else None,
                    artifact_key=key,
                    info=scalars,
                )
            )

    def should_stop(self) -> bool:
        """True once a cancel was requested or the run was taken from this worker."""
        return self._stop.is_set()

    # -- lifecycle ---------------------------------------------------------------
    def start(self) -> DatabaseReporter:
        """Start the heartbeat thread."""
        self._thread.start()
        return self

    def close(self) -> None:
        """Write everything buffered and stop the heartbeat."""
        if self._closed.is_set():
            return
        self._closed.set()
        self.flush(complete_only=False)
        if self._thread.is_alive():
            self._thread.join(timeout=self.heartbeat_s + 5)
        self._heartbeat()

    def flush(self, *, complete_only: bool, progress: int | None = None) -> None:
        """Write buffered points (all, or only steps before the newest).

        With ``progress`` (the work done), the run's ``progress_done`` is
        written in the same transaction. The points' keys are linked to the
        run only while some are new to this reporter.
        """
        if complete_only:
            ready = [p for p in self._buffer if p[0] < self._newest]
            held = [p for p in self._buffer if p[0] >= self._newest]
        else:
            ready, held = self._buffer, []
        new_keys = metrics.finite_keys(ready) - self._linked
        if ready or progress is not None:
            with self.factory() as session, session.begin():
                if ready:
                    self.points_written += metrics.write_points(
                        session, self.run_id, ready, link=bool(new_keys)
                    )
                if progress is not None:
                    session.execute(
                        update(Run)
                        .where(Run.id == self.run_id, Run.attempt == self.attempt)
                        .values(progress_done=progress)
                    )
            self._linked |= new_keys
        self._buffer = held

    def _beat(self) -> None:
        while not self._closed.wait(self.heartbeat_s):
            try:
                self._heartbeat()
            except Exception:  # a missed beat is retried; the reaper tolerates some
                log.exception("heartbeat of run %s failed", self.run_id)

    def _heartbeat(self) -> None:
        with self.factory() as session, session.begin():
            session.execute(
                update(Run)
                .where(Run.id == self.run_id, Run.attempt == self.attempt)
                .values(heartbeat_at=utcnow(), progress_done=self._done)
            )
            state = session.execute(
                select(Run.status, Run.cancel_requested, Run.attempt).where(
                    Run.id == self.run_id
                )
            ).one_or_none()
        if (
            state is None
            or state.cancel_requested
            or state.status != RunStatus.running
            or state.attempt != self.attempt
        ):
            self._stop.set()
