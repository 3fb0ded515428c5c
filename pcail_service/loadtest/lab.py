"""A realistic lab in a fresh service database: users, runs, series, labels, rollouts.

``fill`` adds ``users`` researchers and ``runs`` runs spread over them, with
the configs the launch form makes (every TrainConfig field), a mix of
statuses (``running`` runs first: the reporters write to those), tags,
``series_runs`` runs with ``iterations`` iterations of the keys a PCAIL run
reports, label sets on the registered datasets and five recorded
evaluation episodes per run with series. Rows go in with bulk inserts and
the metric points through :func:`pcail_service.metrics.write_points`, the
workers' own path.
"""

from __future__ import annotations

import gzip
import json
import random
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path

from sqlalchemy import insert, select

from pcail.config import TrainConfig
from pcail_service import metrics
from pcail_service.db import session_factory
from pcail_service.models import (
    Dataset,
    LabelSegment,
    LabelSet,
    Role,
    Rollout,
    Run,
    RunTag,
    User,
)
from pcail_service.security import hash_password

SERIES_KEYS = (
    "eval/return_mean",
    "eval/return_std",
    "train/return_mean",
    "schedule/alpha",
    "schedule/rho",
    "schedule/rbar",
    "loss/disc",
    "loss/policy",
    "loss/value",
    "disc/expert_acc",
    "disc/policy_acc",
    "weights/confidence_mean",
)
"""What a PCAIL run reports every iteration (12 points per iteration)."""
PASSWORD = "bench-password"
"""Every simulated user's password."""
ALGOS = ("pcail", "gail", "2iwil", "bc", "airl", "icgail", "pngail", "wgail")
ENVS = ("Hopper-v5", "Walker2d-v5", "HalfCheetah-v5", "Ant-v5", "Pendulum-v1")
STATUSES = (("pending", 30), ("failed", 40), ("errored", 20), ("cancelled", 40))
"""Statuses besides the running ones and the finished rest."""


@dataclass(frozen=True)
class Lab:
    """What :func:`fill` made: the users' emails, run ids by role."""

    emails: list[str]
    run_ids: list[int]
    series_run_ids: list[int]
    running_ids: list[int]


def user_email(i: int) -> str:
    """The email of simulated user ``i``."""
    return f"user{i}@lab.test"


def fill(
    url: str,
    artifacts: Path,
    *,
    users: int = 10,
    runs: int = 1000,
    series_runs: int = 200,
    iterations: int = 500,
    running: int = 20,
    seed: int = 0,
) -> Lab:
    """Add the lab to the database at ``url`` (migrated, bundled data registered)."""
    rng = random.Random(seed)
    factory = session_factory(url)
    now = datetime.now(UTC)
    with factory() as session, session.begin():
        hashed = hash_password(PASSWORD)
        emails = [user_email(i) for i in range(users)]
        session.execute(
            insert(User),
            [
                {
                    "email": e,
                    "full_name": f"Researcher {i}",
                    "password_hash": hashed,
                    "role": Role.researcher.value,
                }
                for i, e in enumerate(emails)
            ],
        )
        user_ids = list(session.scalars(select(User.id).where(User.email.in_(emails))))
        datasets = session.execute(select(Dataset.id, Dataset.name)).all()
        label_set_ids = _label_sets(session, [d[0] for d in datasets], user_ids)
        statuses = ["running"] * running
        for name, count in STATUSES:
            statuses += [name] * count
        statuses += ["succeeded"] * (runs - len(statuses))
        rows = []
        for i, state in enumerate(statuses):
            rows.append(_run_row(rng, i, state, user_ids, datasets, label_set_ids, now))
        ids = list(session.scalars(insert(Run).returning(Run.id), rows))
        session.execute(
            insert(RunTag),
            [
                {"run_id": run_id, "tag": tag}
                for run_id, row in zip(ids, rows, strict=True)
                for tag in row["config"]["tags"]
            ],
        )
    running_ids = ids[:running]
    series_ids = running_ids + ids[running : running + series_runs - running]
    for run_id in series_ids:
        with factory() as session, session.begin():
            metrics.write_points(session, run_id, series(rng, iterations))
    _rollouts(factory, artifacts, series_ids, iterations)
    return Lab(emails, ids, series_ids, running_ids)


def _run_row(
    rng: random.Random,
    i: int,
    state: str,
    user_ids: list[int],
    datasets: list,
    label_set_ids: list[int],
    now: datetime,
) -> dict:
    algo = ALGOS[i % len(ALGOS)]
    env = ENVS[(i // len(ALGOS)) % len(ENVS)]
    dataset_id, dataset = datasets[i % len(datasets)]
    tags = [f"sweep-{i // 50}", env.split("-")[0].lower()]
    if i % 7 == 0:
        tags.append("paper")
    config = TrainConfig(
        algo=algo,
        env_id=env,
        dataset=dataset,
        seed=i % 5,
        total_timesteps=1_000_000,
        tags=tuple(tags),
    ).to_dict()
    created = now - timedelta(minutes=90 * 24 * 60 * (1 - i / 1000))
    done = state not in ("pending", "running")
    total = config["total_timesteps"]
    progress = total if state == "succeeded" else rng.randrange(total)
    return {
        "name": f"{algo} {env} s{i % 5}",
        "algo": algo,
        "env_id": env,
        "config": config,
        "status": state,
        "dataset_id": dataset_id,
        "label_set_id": label_set_ids[i % len(label_set_ids)] if i % 3 else None,
        "created_by_id": user_ids[i % len(user_ids)],
        "created_at": created,
        "queued_at": created,
        "started_at": None if state == "pending" else created + timedelta(minutes=1),
        "finished_at": created + timedelta(hours=3) if done else None,
        "heartbeat_at": now if state == "running" else None,
        "worker": None if state == "pending" else f"worker-{i % 4}@lab",
        "progress_done": 0 if state == "pending" else progress,
        "progress_total": total,
        "score": rng.uniform(-1500, 3500) if state == "succeeded" else None,
        "iterations": 500 if state == "succeeded" else None,
        "timesteps": total if state == "succeeded" else None,
        "error": "RuntimeError: simulated failure" if state == "failed" else None,
        "traceback": "Traceback ...\nRuntimeError: simulated failure"
        if state == "failed"
        else None,
        "out_prefix": None,
    }


def series(rng: random.Random, iterations: int, first: int = 0) -> list:
    """``iterations`` iterations of :data:`SERIES_KEYS`, from step ``first`` on."""
    points = []
    for it in range(first, first + iterations):
        step = (it + 1) * 2048
        for k, key in enumerate(SERIES_KEYS):
            points.append((step, key, rng.gauss(it * 0.01 * (k + 1), 1.0)))
    return points


def _label_sets(session, dataset_ids: list[int], user_ids: list[int]) -> list[int]:
    """Two label sets per dataset, each with 40 labeled segments."""
    ids = []
    for d in dataset_ids:
        for version in (1, 2):
            label_set = LabelSet(
                dataset_id=d,
                name="lab labels",
                version=version,
                frozen=version == 1,
                created_by_id=user_ids[0],
            )
            session.add(label_set)
            session.flush()
            ids.append(label_set.id)
            session.execute(
                insert(LabelSegment),
                [
                    {
                        "label_set_id": label_set.id,
                        "trajectory": j % 10,
                        "t0": 20 * (j // 10),
                        "t1": 20 * (j // 10) + 20,
                        "label": float(j % 2),
                        "created_by_id": user_ids[j % len(user_ids)],
                    }
                    for j in range(40)
                ],
            )
    return ids


def _rollouts(factory, artifacts: Path, run_ids: list[int], iterations: int) -> None:
    """Five recorded episodes per run: a small recording artifact and its row."""
    recording = gzip.compress(
        json.dumps({"env_id": "Pendulum-v1", "qpos": [[0.0, 0.1]] * 200}).encode()
    )
    rows = []
    for run_id in run_ids:
        for episode in range(5):
            key = f"runs/{run_id}/rollouts/{episode}.json.gz"
            path = artifacts / key
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(recording)
            rows.append(
                {
                    "run_id": run_id,
                    "step": (episode + 1) * iterations * 2048 // 5,
                    "episode": episode,
                    "ret": -200.0 + 30 * episode,
                    "length": 200,
                    "artifact_key": key,
                    "info": {"outcome": "timeout"},
                }
            )
    with factory() as session, session.begin():
        session.execute(insert(Rollout), rows)
