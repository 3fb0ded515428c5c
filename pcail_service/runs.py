"""The run lifecycle on the API side: validate, commit, then enqueue.

Rules (docs/architecture.md, a run's life): a run row is committed ``pending``
before its id is sent to the queue; a cancel of a pending run ends it at
once, of a running one sets the flag the worker's ``should_stop`` reads;
retry starts a new attempt of the same row, resuming from the checkpoint
when the run was ``lost``; clone makes a new run from a changed config.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from sqlalchemy import delete, func, select
from sqlalchemy.orm import Session

from pcail.config import ConfigError, TrainConfig
from pcail.data.env_ids import env_dims
from pcail.methods import method_spec
from pcail_service import datasets, models
from pcail_service.env_policy import DEFAULT_ALLOWED_ENVS, check_env_allowed
from pcail_service.models import TERMINAL, RunStatus, utcnow
from pcail_service.queue import RunQueue


class Conflict(Exception):
    """The run is not in a status that allows the request."""


def deep_merge(base: Mapping[str, Any], changes: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` applied; nested objects merge key by key."""
    merged = copy.deepcopy(dict(base))
    for key, value in changes.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def resolve_dataset(
    session: Session,
    name: Any,
    env_id: str,
    dataset_id: int | None,
    roots: Sequence[Path] = (),
) -> models.Dataset:
    """The registered dataset a run trains on: ``dataset_id``'s, else ``name``'s.

    The config names it by registered name, server path or content hash
    (``sha256:<hex>``, what a downloaded config holds). A config naming a file
    that is not registered yet registers it, in the caller's transaction: a
    request that fails later stores nothing.

    Raises:
        ConfigError: When the dataset is unknown or does not fit the task.
    """
    row: models.Dataset | None
    if dataset_id is not None:
        row = session.get(models.Dataset, dataset_id)
        if row is None:
            raise ConfigError(
                "dataset_id",
                f"dataset {dataset_id} does not exist (any more); choose another",
            )
    else:
        if not isinstance(name, str) or not name:
            raise ConfigError(
                "dataset", "a dataset path, name or dataset_id is required"
            )
        if name.startswith("sha256:"):
            row = session.scalar(
                select(models.Dataset)
                .where(models.Dataset.content_hash == name.removeprefix("sha256:"))
                .order_by(models.Dataset.id)
                .limit(1)
            )
            if row is None:
                raise ConfigError(
                    "dataset",
                    f"no dataset with content {name} is registered here; upload "
                    "that file first",
                )
        else:
            row = session.scalar(
                select(models.Dataset).where(
                    (models.Dataset.name == name) | (models.Dataset.path == name)
                )
            )
        if row is None:
            row = _register_path(session, name, env_id, roots)
    return row


def _register_path(
    session: Session, path: str, env_id: str, roots: Sequence[Path]
) -> models.Dataset:
    from pcail.data import DatasetError

    try:
        datasets.check_path(Path(path), roots)
        return datasets.register(
            session,
            name=path,
            path=Path(path),
            env_id=env_id,
            source="file",
        )
    except DatasetError as exc:
        raise ConfigError("dataset", str(exc)) from exc


def check_fits(config: TrainConfig, dataset: models.Dataset) -> None:
    """Refuse a dataset whose widths are not the task's."""
    dims = env_dims(config.env_id)
    if dims is not None and dims != (dataset.obs_dim, dataset.act_dim):
        raise ConfigError(
            "dataset",
            f"{dataset.name}: observations x actions are {dataset.obs_dim} x "
            f"{dataset.act_dim}, but {config.env_id} has {dims[0]} x {dims[1]}",
        )


def _shown(dataset: models.Dataset) -> str:
    """How a message names a dataset: its name, never a server path."""
    return f"dataset {dataset.id}" if "/" in dataset.name[:1] else dataset.name


def check_can_run(
    config: TrainConfig, dataset: models.Dataset, label_set: models.LabelSet | None
) -> None:
    """Refuse a run that is sure to fail: labels or next states it cannot have.

    A label-reading method (its :mod:`pcail.methods` entry says which) needs a
    label set, or labels simulated at ``label_fraction > 0`` from the
    dataset's ground-truth confidence; AIRL needs next states.

    Raises:
        ConfigError: Saying what to choose instead, in the form's terms.
    """
    stats, spec = dataset.stats or {}, method_spec(config.algo)
    if spec.reads_labels and label_set is None:
        if not stats.get("has_confidence"):
            raise ConfigError(
                "label_set_id",
                f"{config.algo} reads labels, and {_shown(dataset)} has no "
                "ground-truth confidence to simulate them from: choose a label set "
                "of this dataset, or a method that reads no labels (gail, airl, "
                "wgail, bc)",
            )
        if config.label_fraction <= 0:
            raise ConfigError(
                "label_fraction",
                f"{config.algo} reads labels: set a label fraction above 0, or "
                "choose a label set",
            )
    if spec.needs_next_obs and not stats.get("has_next_obs", True):
        raise ConfigError(
            "dataset",
            f"{config.algo} needs next states, and {_shown(dataset)} holds only "
            "state-action pairs: choose a dataset of whole trajectories, or "
            "another method",
        )


def _label_set(
    session: Session, label_set_id: int | None, dataset: models.Dataset
) -> models.LabelSet | None:
    if label_set_id is None:
        return None
    label_set = session.get(models.LabelSet, label_set_id)
    if label_set is None:
        raise ConfigError("label_set_id", f"no label set with id {label_set_id}")
    if label_set.dataset_id != dataset.id:
        raise ConfigError(
            "label_set_id",
            f"label set {label_set_id} labels dataset {label_set.dataset_id}, "
            f"not {dataset.id}",
        )
    label_set.frozen = True
    return label_set


_BY_ID = "(dataset_id)"
"""What a config that names its dataset by ``dataset_id`` holds until resolved."""

MAX_TAGS = 50
"""Most tags a run may have."""
MAX_TAG_LENGTH = 100
"""Longest tag (the ``run_tags.tag`` column)."""


def check_tags(tags: Any) -> None:
    """Refuse more than :data:`MAX_TAGS` tags or one over :data:`MAX_TAG_LENGTH`.

    Raises:
        ConfigError: On ``tags``.
    """
    if not isinstance(tags, list | tuple):
        raise ConfigError("tags", "must be a list of text tags")
    if len(tags) > MAX_TAGS:
        raise ConfigError("tags", f"at most {MAX_TAGS} tags, got {len(tags)}")
    for tag in tags:
        if not isinstance(tag, str) or not 1 <= len(tag) <= MAX_TAG_LENGTH:
            raise ConfigError(
                "tags",
                f"each tag is text of 1 to {MAX_TAG_LENGTH} characters; one is "
                f"{len(tag) if isinstance(tag, str) else type(tag).__name__} long",
            )


def new_run(
    session: Session,
    config_data: Mapping[str, Any],
    *,
    user_id: int | None,
    name: str = "",
    dataset_id: int | None = None,
    label_set_id: int | None = None,
    sweep_id: int | None = None,
    parent_id: int | None = None,
    roots: Sequence[Path] = (),
    allowed_envs: Sequence[str] = DEFAULT_ALLOWED_ENVS,
) -> models.Run:
    """Validate a config and add its pending run (flushed, not committed).

    The config is parsed once, before its dataset is looked up (so a wrong
    field is named before anything is registered), and stored resolved: the
    dataset's path and the task's defaults filled in, as the worker reads it.
    ``roots`` are the folders a not yet registered dataset path may lie in;
    ``allowed_envs`` the tasks the administrator allows
    (:mod:`pcail_service.env_policy`), checked before anything else.

    Raises:
        ConfigError: Naming the field at fault; nothing is added then.
    """
    data = dict(config_data)
    check_env_allowed(data.get("env_id"), allowed_envs)
    check_tags(data.get("tags") or ())
    if data.get("label_file") is not None:
        raise ConfigError(
            "label_file",
            "label files are not accepted through the API; pass label_set_id "
            "(a label set of the dataset) instead",
        )
    named = data.get("dataset")
    config = TrainConfig.from_dict({**data, "dataset": named or _BY_ID})
    dataset = resolve_dataset(session, named, config.env_id, dataset_id, roots)
    config = dataclasses.replace(config, dataset=dataset.path)
    check_fits(config, dataset)
    label_set = _label_set(session, label_set_id, dataset)
    check_can_run(config, dataset, label_set)
    run = models.Run(
        name=name,
        algo=config.algo,
        env_id=config.env_id,
        config=config.to_dict(),
        status=RunStatus.pending.value,
        dataset_id=dataset.id,
        label_set_id=label_set.id if label_set else None,
        sweep_id=sweep_id,
        parent_id=parent_id,
        created_by_id=user_id,
        progress_total=config.progress_total,
        tags=[models.RunTag(tag=t) for t in dict.fromkeys(config.tags)],
    )
    session.add(run)
    session.flush()
    run.out_prefix = f"runs/{run.id}"
    return run


class TooManyActive(ConfigError):
    """The user has as many pending and running runs as the cap allows."""


def check_active_cap(
    session: Session, user_id: int, settings: Any, adding: int
) -> None:
    """Refuse ``adding`` more runs when the user would pass ``max_active_runs``.

    Raises:
        TooManyActive: Saying how many are active (answered 429).
    """
    cap = settings.max_active_runs
    if cap <= 0:
        return
    active = session.scalar(
        select(func.count())
        .select_from(models.Run)
        .where(
            models.Run.created_by_id == user_id,
            models.Run.status.in_([RunStatus.pending.value, RunStatus.running.value]),
        )
    )
    if (active or 0) + adding > cap:
        raise TooManyActive(
            "runs",
            f"you have {active} pending or running runs and the limit is {cap} "
            f"(PCAIL_MAX_ACTIVE_RUNS); {adding} more would pass it. Wait for some "
            "to finish or cancel them",
        )


def submit(session: Session, queue: RunQueue, runs: list[models.Run]) -> None:
    """Commit the runs, then enqueue each (the only order that never loses one).

    A run the broker refuses ends ``errored`` with the broker's message.
    """
    session.commit()
    for run in runs:
        try:
            queue.enqueue(run.id, run.attempt)
        except Exception as exc:  # the broker's failure is stored on the run
            run.status = RunStatus.errored.value
            run.error = f"could not queue the run: {exc}"
            run.finished_at = utcnow()
        else:
            run.queued_at = utcnow()
    session.commit()


def cancel(session: Session, run: models.Run) -> None:
    """End a pending run now, or ask a running one to stop."""
    if run.status == RunStatus.pending:
        run.status = RunStatus.cancelled.value
        run.finished_at = utcnow()
    elif run.status == RunStatus.running:
        run.cancel_requested = True
    else:
        raise Conflict(
            f"run {run.id} is {run.status}; only pending or running runs cancel"
        )
    session.commit()


def retry(session: Session, run: models.Run) -> None:
    """Start a new attempt; a lost run resumes from its checkpoint (not committed).

    Only where a retry can change the outcome: errored (an unexpected error),
    cancelled or lost runs. A failed run failed on its config or data, which a
    retry repeats; it is cloned with a change instead.
    """
    if run.status == RunStatus.failed:
        raise Conflict(
            f"run {run.id} failed on its config or data, and a retry would fail "
            "the same way: clone it with a change instead"
        )
    if run.status not in TERMINAL or run.status == RunStatus.succeeded:
        raise Conflict(
            f"run {run.id} is {run.status}; only errored, cancelled or lost runs "
            "are retried"
        )
    run.resume = run.status == RunStatus.lost
    if not run.resume:
        session.execute(delete(models.Metric).where(models.Metric.run_id == run.id))
        session.execute(delete(models.Rollout).where(models.Rollout.run_id == run.id))
    run.status = RunStatus.pending.value
    run.attempt += 1
    run.cancel_requested = False
    for field in ("error", "traceback", "score", "finished_at", "started_at", "worker"):
        setattr(run, field, None)
    run.progress_done = 0


def clone_config(run: models.Run, changes: Mapping[str, Any]) -> dict[str, Any]:
    """The config of a clone: the run's config with ``changes`` merged in."""
    return deep_merge(run.config, changes)
