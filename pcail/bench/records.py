"""A suite's stored runs read back as plain :class:`RunRecord` values.

Only cells that are done count (:meth:`pcail.bench.store.SuiteStore.state`
with the suite's current config), so results of an older budget never mix
into a report. From each run folder: ``result.json`` (score, iterations,
timesteps, wall time) and the evaluations in its metrics (plain or
compacted, :func:`pcail.bench.store.read_run_metrics`): the learning
curve ``(time/timesteps, eval/return_mean)`` and, for the USV, the task
metrics averaged over the same last 5 evaluations as the score.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from pcail.bench.store import SuiteStore, read_run_metrics
from pcail.bench.suites import RunSpec, Suite

TASK_METRICS = (
    "success_rate",
    "path_efficiency",
    "safety_rate",
    "collision_rate",
    "timeout_rate",
    "length_mean",
)
"""Task metrics (``eval/<name>``) carried by a record: the USV task's, its
outcome shares (success / collision / timeout) and, on every task, the mean
evaluation episode length, where a survival bias shows first."""
LAST_EVALS = 5
"""Evaluations averaged into a run's score (docs/algorithms.md)."""


@dataclasses.dataclass(frozen=True)
class RunRecord:
    """One finished run.

    Attributes:
        run_id: the cell's id (``<dataset>/<method>/<lf>/s<seed>``).
        dataset: the dataset key; ``env_id`` its task.
        method: the algorithm.
        label_fraction: labeled fraction, None for methods that read no labels.
        seed: the run's seed.
        score: mean eval return of the last 5 evaluations.
        iterations, timesteps, wall_s: the run's size and training wall time.
        curve: ``(timesteps, eval return)`` of every evaluation; BC's
            timesteps are 0 (it never steps the environment).
        task_metrics: :data:`TASK_METRICS` over the last 5 evaluations (NaN
            if never defined, e.g. path efficiency without a success).
    """

    run_id: str
    dataset: str
    env_id: str
    method: str
    label_fraction: float | None
    seed: int
    score: float
    iterations: int
    timesteps: int
    wall_s: float
    curve: tuple[tuple[float, float], ...] = ()
    task_metrics: dict[str, float] = dataclasses.field(default_factory=dict)


def _mean_defined(values: list[float]) -> float:
    kept = [v for v in values if v is not None and not math.isnan(v)]
    return sum(kept) / len(kept) if kept else math.nan


def _evaluations(folder: Path) -> list[dict[str, float]]:
    return [
        _with_outcomes(m) for m in read_run_metrics(folder) if "eval/return_mean" in m
    ]


def _with_outcomes(row: dict[str, float]) -> dict[str, float]:
    """A USV evaluation row with its collision and timeout shares, derived from
    success and safety where a run stored before them lacks them (an episode
    ends by success, collision or the step limit)."""
    if "eval/safety_rate" not in row or "eval/timeout_rate" in row:
        return row
    safety, success = row["eval/safety_rate"], row["eval/success_rate"]
    return {
        **row,
        "eval/collision_rate": 1.0 - safety,
        "eval/timeout_rate": safety - success,
    }


def load_records(suite: Suite, root: str | Path) -> list[RunRecord]:
    """Every done cell of ``suite`` under ``root``, in the suite's order."""
    store = SuiteStore(root, suite.name)
    return [
        run_record(spec, store)
        for spec in suite.runs()
        if store.state(spec.run_id, suite.config(spec, "-")) == "done"
    ]


def run_record(spec: RunSpec, store: SuiteStore) -> RunRecord:
    """The record of a cell that holds a result (current or not)."""
    result = store.result(spec.run_id)
    assert result is not None
    evals = _evaluations(store.run_dir(spec.run_id))
    last = evals[-LAST_EVALS:]
    return RunRecord(
        run_id=spec.run_id,
        dataset=spec.task.dataset.key,
        env_id=spec.task.dataset.env_id,
        method=spec.method,
        label_fraction=spec.label_fraction,
        seed=spec.seed,
        score=float(result["score"]),
        iterations=int(result["iterations"]),
        timesteps=int(result["timesteps"]),
        wall_s=float(result["wall_s"]),
        curve=tuple(
            (float(m.get("time/timesteps", 0.0)), float(m["eval/return_mean"]))
            for m in evals
        ),
        task_metrics={
            name: _mean_defined([m.get(f"eval/{name}", math.nan) for m in last])
            for name in TASK_METRICS
            if any(f"eval/{name}" in m for m in evals)
        },
    )
