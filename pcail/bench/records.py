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
from pcail.bench.suites import Suite

TASK_METRICS = ("success_rate", "path_efficiency", "safety_rate")
"""USV metrics (``eval/<name>``) carried by a record."""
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
        task_metrics: USV metrics over the last 5 evaluations (NaN if never
            defined, e.g. path efficiency without a success).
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
    return [m for m in read_run_metrics(folder) if "eval/return_mean" in m]


def load_records(suite: Suite, root: str | Path) -> list[RunRecord]:
    """Every done cell of ``suite`` under ``root``, in the suite's order."""
    store = SuiteStore(root, suite.name)
    records = []
    for spec in suite.runs():
        if store.state(spec.run_id, suite.config(spec, "-")) != "done":
            continue
        result = store.result(spec.run_id)
        assert result is not None
        folder = store.run_dir(spec.run_id)
        evals = _evaluations(folder)
        last = evals[-LAST_EVALS:]
        records.append(
            RunRecord(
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
        )
    return records
