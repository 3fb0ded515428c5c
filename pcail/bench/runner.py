"""Run a suite's missing cells in parallel worker processes.

:func:`plan` resolves every dataset once and sorts the matrix into cells
that are done, cells to run (fresh or resumed, :mod:`pcail.bench.store`)
and cells whose dataset is unavailable. :func:`run_suite` runs the missing
ones through :func:`pcail.training.run` in a ``spawn`` pool of ``jobs`` worker
processes with one torch thread each, in the suite's seed-major order (a
half-finished suite has every cell at its first seeds), records each outcome
in the suite index as it arrives, and draws a progress bar: runs done, ETA,
latest scores. A run that raises is recorded as failed and the suite goes
on; interrupting the suite leaves every run's checkpoint, so the next
invocation resumes it.

:func:`run_parallel` is that pool on its own, for any picklable job function:
``pcail bench peer`` runs its cells through it too.
"""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import os
import traceback
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TypeVar

from pcail.bench.datasets import DatasetUnavailable, dataset_path
from pcail.bench.store import SuiteStore, compact_run
from pcail.bench.suites import Suite


@dataclasses.dataclass(frozen=True)
class Job:
    """One run for a worker: its config as plain data, folder and resume flag."""

    run_id: str
    config: dict[str, Any]
    out_dir: str
    resume: bool


@dataclasses.dataclass
class Plan:
    """A suite's matrix sorted by what is left to do."""

    done: list[str]
    jobs: list[Job]
    unavailable: dict[str, str]

    @property
    def total(self) -> int:
        return len(self.done) + len(self.jobs) + len(self.unavailable)


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What one invocation did."""

    total: int
    done_before: int
    ran: int
    failed: int
    unavailable: int


def plan(suite: Suite, store: SuiteStore) -> Plan:
    """Sort the matrix into done, to run, and unavailable cells."""
    paths: dict[str, Path | str] = {}
    for task in suite.tasks:
        key = task.dataset.key
        try:
            paths[key] = dataset_path(task.dataset, store.root)
        except DatasetUnavailable as exc:
            paths[key] = str(exc)
    done, jobs, unavailable = [], [], {}
    for spec in suite.runs():
        path = paths[spec.task.dataset.key]
        if isinstance(path, str):
            unavailable[spec.run_id] = path
            continue
        config = suite.config(spec, str(path))
        state = store.state(spec.run_id, config)
        if state == "done":
            done.append(spec.run_id)
        else:
            jobs.append(
                Job(
                    spec.run_id,
                    config.to_dict(),
                    str(store.run_dir(spec.run_id)),
                    resume=state == "resume",
                )
            )
    return Plan(done, jobs, unavailable)


T = TypeVar("T")
R = TypeVar("R")


def _init_worker() -> None:
    os.environ["OMP_NUM_THREADS"] = "1"
    import torch

    torch.set_num_threads(1)


def execute(job: Job) -> dict[str, Any]:
    """Run one job (in a worker); never raises, the outcome says what happened."""
    from pcail.config import TrainConfig
    from pcail.training import run

    try:
        result = run(
            TrainConfig.from_dict(job.config), out_dir=job.out_dir, resume=job.resume
        )
    except Exception as exc:
        return {
            "run_id": job.run_id,
            "status": "failed",
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
        }
    if not result.stopped:
        compact_run(Path(job.out_dir))
    return {"run_id": job.run_id, "status": "done", "result": result.to_dict()}


def run_parallel(
    fn: Callable[[T], R], items: Sequence[T], jobs: int, bar: Any
) -> Iterator[R]:
    """``fn`` of each item in a ``spawn`` pool of at most ``jobs`` worker
    processes with one torch thread each; the outcomes as they arrive, the
    progress bar ``bar`` advanced after each."""
    if not items:
        return
    context = mp.get_context("spawn")
    with context.Pool(min(jobs, len(items)), _init_worker) as pool:
        for out in pool.imap_unordered(fn, items):
            yield out
            bar.update(1)


def run_suite(
    suite: Suite, root: str | Path, *, jobs: int = 2, progress: bool = True
) -> Outcome:
    """Run every missing cell of ``suite`` into ``root`` (see module docstring)."""
    from tqdm import tqdm

    store = SuiteStore(root, suite.name)
    todo = plan(suite, store)
    for run_id, reason in todo.unavailable.items():
        store.record(run_id, "unavailable", reason=reason)
    bar = tqdm(
        total=todo.total - len(todo.unavailable),
        initial=len(todo.done),
        desc=f"bench {suite.name}",
        unit="run",
        disable=not progress,
        dynamic_ncols=True,
    )
    failed = 0
    try:
        for out in run_parallel(execute, todo.jobs, jobs, bar):
            failed += _record(store, out, bar)
    finally:
        bar.close()
    return Outcome(
        todo.total, len(todo.done), len(todo.jobs), failed, len(todo.unavailable)
    )


def _record(store: SuiteStore, out: dict[str, Any], bar: Any) -> int:
    run_id = out["run_id"]
    if out["status"] == "done":
        result = out["result"]
        store.record(run_id, "done", result=result)
        bar.set_postfix_str(f"{run_id}: {result['score']:.1f}", refresh=False)
        return 0
    store.record(run_id, "failed", error=out["error"], traceback=out["traceback"])
    bar.write(f"failed: {run_id}: {out['error']}")
    return 1
