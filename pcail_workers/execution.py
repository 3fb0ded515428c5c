"""One attempt of one run, from the queued id to its final status.

The steps: claim the row (``pending`` -> ``running``, only for the attempt
the message names, so a redelivered or stale message never runs a run
twice), read the library's :class:`~pcail.config.TrainConfig` as the API
stored it (validated and resolved), point it at local copies of the dataset
and label set, call
``pcail.training.run`` with a :class:`~pcail_workers.reporter.DatabaseReporter`, and
store the outcome: ``succeeded``, ``cancelled`` (the loop stopped on
request), ``failed`` (an expected error: bad config, missing or unfit
dataset) or ``errored`` (anything else, traceback kept). The run's output
folder (checkpoints, policy) goes to the artifact store either way.
"""

from __future__ import annotations

import dataclasses
import json
import logging
import traceback
from pathlib import Path
from typing import Any

from sqlalchemy import CursorResult, update
from sqlalchemy.orm import Session, sessionmaker

from pcail.config import ConfigError, TrainConfig
from pcail.data import DatasetError
from pcail.reporting import MultiReporter
from pcail.trackers import Tracker, open_trackers
from pcail.training import run as train
from pcail_service import datasets, label_store
from pcail_service.artifacts import ArtifactStore, make_store
from pcail_service.db import session_factory
from pcail_service.models import Dataset, LabelSet, Run, RunStatus, Worker, utcnow
from pcail_service.settings import Settings
from pcail_workers.reporter import DatabaseReporter

log = logging.getLogger(__name__)

EXPECTED_ERRORS = (ConfigError, DatasetError, ValueError, FileNotFoundError)
"""Errors that mean the run cannot work as asked: it ends ``failed``."""


def claim(
    factory: sessionmaker[Session], run_id: int, attempt: int, worker: str
) -> bool:
    """Take a pending attempt for this worker; False when it is not pending."""
    now = utcnow()
    with factory() as session, session.begin():
        taken: CursorResult = session.execute(  # type: ignore[assignment]
            update(Run)
            .where(
                Run.id == run_id,
                Run.attempt == attempt,
                Run.status == RunStatus.pending.value,
            )
            .values(
                status=RunStatus.running.value,
                started_at=now,
                heartbeat_at=now,
                worker=worker,
            )
        )
        if taken.rowcount:
            session.execute(
                update(Worker).where(Worker.hostname == worker).values(run_id=run_id)
            )
    return bool(taken.rowcount)


def finish(
    factory: sessionmaker[Session], run: Run, state: RunStatus, **values: Any
) -> bool:
    """Store the outcome, unless the attempt was taken away (lost, retried)."""
    with factory() as session, session.begin():
        done: CursorResult = session.execute(  # type: ignore[assignment]
            update(Run)
            .where(
                Run.id == run.id,
                Run.attempt == run.attempt,
                Run.status == RunStatus.running.value,
            )
            .values(status=state.value, finished_at=utcnow(), **values)
        )
        session.execute(
            update(Worker).where(Worker.run_id == run.id).values(run_id=None)
        )
    return bool(done.rowcount)


def prepare(
    session: Session, run: Run, settings: Settings, store: ArtifactStore, out_dir: Path
) -> TrainConfig:
    """The run's stored config, its dataset and label set made local files.

    Only where the files lie changes: the dataset's copy in this worker's
    cache (the stored path where the store is local), and the label set
    exported beside the run's outputs (a label set is versioned in the
    database; the library reads a file).
    """
    config = TrainConfig.from_dict(run.config)
    dataset, label_file = config.dataset, config.label_file
    if run.dataset_id is not None:
        row = session.get(Dataset, run.dataset_id)
        if row is not None:
            path = datasets.local_file(row, store, settings.work_root / "cache")
            dataset = str(path)
    if run.label_set_id is not None:
        label_set = session.get(LabelSet, run.label_set_id)
        if label_set is None:
            raise ConfigError("label_set_id", f"label set {run.label_set_id} is gone")
        path = out_dir / "labels.json"
        path.write_text(json.dumps(label_store.export(session, label_set), indent=1))
        label_file = str(path)
    return dataclasses.replace(config, dataset=dataset, label_file=label_file)


def output_dir(settings: Settings, store: ArtifactStore, run: Run) -> Path:
    """Where the run writes: the store's own folder when local, else scratch."""
    prefix = run.out_prefix or f"runs/{run.id}"
    out = store.local_dir(prefix) or settings.work_root / prefix
    out.mkdir(parents=True, exist_ok=True)
    if run.resume:
        store.pull_dir(prefix, out)
    return out


def execute(settings: Settings, run_id: int, attempt: int, worker: str) -> str:
    """Run one attempt; returns the final status (or ``skipped``)."""
    factory = session_factory(settings.sqlalchemy_url)
    if not claim(factory, run_id, attempt, worker):
        log.info("run %s attempt %s is not pending; skipped", run_id, attempt)
        return "skipped"
    store = make_store(settings)
    with factory() as session:
        run = session.get(Run, run_id)
        assert run is not None
        session.expunge(run)
    reporter: DatabaseReporter | None = None
    trackers: list[Tracker] = []
    out_dir: Path | None = None
    try:
        out_dir = output_dir(settings, store, run)
        with factory() as session:
            config = prepare(session, run, settings, store, out_dir)
        reporter = DatabaseReporter(
            factory,
            store,
            run,
            flush_points=settings.metrics_flush_points,
            heartbeat_s=settings.heartbeat_s,
        ).start()
        trackers = open_trackers(settings.trackers, config, out_dir)
        sink = MultiReporter([reporter, *trackers]) if trackers else reporter
        result = train(config, out_dir=out_dir, reporter=sink, resume=run.resume)
        reporter.close()
        for tracker in trackers:
            tracker.close(result.score)
        trackers = []
        state = RunStatus.cancelled if result.stopped else RunStatus.succeeded
        values: dict[str, Any] = {
            "score": result.score,
            "iterations": result.iterations,
            "timesteps": result.timesteps,
        }
    except EXPECTED_ERRORS as exc:
        state = RunStatus.failed
        values = {"error": str(exc), "traceback": traceback.format_exc()}
    except Exception as exc:  # any other failure is the run's, stored with it
        state = RunStatus.errored
        values = {
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
        }
    finally:
        if reporter is not None:
            reporter.close()
        for tracker in trackers:  # the run failed: its trackers say so
            tracker.close(None)
        if out_dir is not None:
            _push_outputs(store, run, out_dir)
    finish(factory, run, state, **values)
    return state.value


def _push_outputs(store: ArtifactStore, run: Run, out_dir: Path) -> None:
    try:
        store.push_dir(run.out_prefix or f"runs/{run.id}", out_dir)
    except Exception:  # the run's status matters more than its upload
        log.exception("could not store the outputs of run %s", run.id)
