"""The label-noise suite: what wrong labels cost each label-using method.

Every cell is a label-using method on one task, seed and *label condition*:

- ``clean``: the simulated labels of every other suite (20 % of the
  transitions, :func:`pcail.data.label_sets.simulate_labels` with the run's
  seed exactly as :func:`pcail.run_inputs.step_labels` draws them), so these
  cells are the ones ``paper-core`` and ``ablation`` already hold;
- ``flip20`` / ``flip40``: the same label set with 20 / 40 % of its
  segments flipped (:func:`pcail.data.label_noise.flip_labels`);
- ``2x85-majority``: the same segments answered by two simulated labelers
  at 85 % accuracy, resolved by majority; the segments they disagree on
  (25.5 % expected) go to review, which nobody does, so they are left out
  (:func:`pcail.data.label_noise.labeler_consensus`).

A noisy condition's label set is written once per cell as
``<root>/labels/<run id>.json`` and the run reads it as its ``label_file``
(its ``inputs_hash`` then covers the noisy labels); the clean cells keep the
suites' usual ``label_fraction``. Run ids are those of
:class:`pcail.bench.suites.RunSpec` with the condition after the label
fraction (``hopper-2iwil/pcail/lf200-flip20/s0``; clean cells unchanged).

The report section (:func:`report_section`) gives per task a table of the
IQM score [95 % CI over seeds] per method and condition and the *loss per
20 % flipped*: minus the least-squares slope of the IQM against the flipped
share over {0, 0.2, 0.4}, times 0.2 (score points lost per 20 points of
flipped labels; positive is a loss).

Run it (long: 4 methods x 2 tasks x 4 conditions x 5 seeds = 160 runs at
1M timesteps; the clean 40 are shared with ``paper-core``)::

    python -m pcail.bench.label_noise run --root ROOT --jobs 2
    python -m pcail.bench.label_noise report --root ROOT
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import multiprocessing as mp
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pcail.bench.datasets import DatasetUnavailable, dataset_path
from pcail.bench.runner import Job, _init_worker, execute
from pcail.bench.stats import CellStats, cell_stats
from pcail.bench.store import SuiteStore
from pcail.bench.suites import (
    USV_OPERATORS,
    RunSpec,
    Suite,
    TaskSpec,
    pairs_dataset,
)
from pcail.config import TrainConfig


@dataclasses.dataclass(frozen=True)
class LabelCondition:
    """How a cell's simulated labels are made wrong.

    Attributes:
        flip: share of the label set's segments flipped.
        labelers: simulated labelers answering every segment (0: none, the
            simulated labels themselves).
        accuracy: each simulated labeler's chance of the right answer.
        rule: consensus rule of the simulated labelers.
    """

    flip: float = 0.0
    labelers: int = 0
    accuracy: float = 0.85
    rule: str = "majority"

    @property
    def key(self) -> str:
        """``clean``, ``flip20``, ``2x85-majority``...; part of the run id."""
        if self.labelers:
            return f"{self.labelers}x{round(100 * self.accuracy)}-{self.rule}"
        return f"flip{round(100 * self.flip)}" if self.flip else "clean"

    @property
    def clean(self) -> bool:
        return self.flip == 0 and self.labelers == 0


CONDITIONS = (
    LabelCondition(),
    LabelCondition(flip=0.2),
    LabelCondition(flip=0.4),
    LabelCondition(labelers=2, accuracy=0.85),
)
"""The suite's label conditions; the flipped ones give the loss per 20 %."""

SUITE = Suite(
    name="label-noise",
    description=(
        "pcail, pcail-d, 2iwil and pngail on Hopper pairs and USV operators "
        "(1M timesteps), 20 % labeled: clean, 20 % and 40 % of the labels "
        "flipped, and two simulated 85 %-accurate labelers by majority; 5 seeds"
    ),
    tasks=(
        TaskSpec(pairs_dataset("hopper", "Hopper-v5"), 1_000_000, (0.2,)),
        TaskSpec(USV_OPERATORS, 1_000_000, (0.2,)),
    ),
    methods=("pcail", "pcail-d", "2iwil", "pngail"),
    seeds=(0, 1, 2, 3, 4),
)


@dataclasses.dataclass(frozen=True)
class NoisyCell:
    """One cell: the usual run spec and its label condition."""

    spec: RunSpec
    condition: LabelCondition

    @property
    def run_id(self) -> str:
        if self.condition.clean:
            return self.spec.run_id
        data, method, lf, seed = self.spec.run_id.split("/")
        return f"{data}/{method}/{lf}-{self.condition.key}/{seed}"


def cells(
    suite: Suite = SUITE, conditions: Sequence[LabelCondition] = CONDITIONS
) -> list[NoisyCell]:
    """The matrix, seed-major: every condition of every cell at seed 0 first."""
    return [NoisyCell(spec, c) for spec in suite.runs() for c in conditions]


def label_file(root: Path, cell: NoisyCell) -> Path:
    """Where a noisy cell's label set lives."""
    return Path(root) / "labels" / f"{cell.run_id}.json"


def noisy_labels(config: TrainConfig, condition: LabelCondition):
    """The label set a cell trains on: the run's simulated labels (the draw
    of :func:`pcail.run_inputs.step_labels`), made wrong by ``condition``."""
    from pcail.data.label_noise import flip_labels, labeler_consensus
    from pcail.data.label_sets import simulate_labels
    from pcail.data.loading import load_dataset

    dataset = load_dataset(config.dataset, env_id=config.env_id)
    labels = simulate_labels(
        dataset,
        config.label_fraction,
        rng=np.random.default_rng([config.seed, 1]),
        threshold=None if config.soft_labels else config.label_threshold,
        stratified=config.stratified_labels,
    )
    if condition.labelers:
        labels = labeler_consensus(
            labels,
            condition.labelers,
            condition.accuracy,
            rule=condition.rule,  # type: ignore[arg-type]
            rng=np.random.default_rng([config.seed, 2]),
        )
    if condition.flip:
        labels = flip_labels(
            labels, condition.flip, rng=np.random.default_rng([config.seed, 3])
        )
    return dataclasses.replace(labels, meta={**labels.meta, "condition": condition.key})


def cell_config(suite: Suite, cell: NoisyCell, dataset: str, root: Path) -> TrainConfig:
    """The cell's config: the suite's, with the noisy label file if any."""
    config = suite.config(cell.spec, dataset)
    if cell.condition.clean:
        return config
    return dataclasses.replace(
        config,
        label_file=str(label_file(root, cell)),
        tags=(*config.tags[:-1], cell.run_id),
    )


def plan(suite: Suite, root: Path) -> tuple[list[str], list[Job], dict[str, str]]:
    """Done cells, jobs (label files written as needed) and unavailable cells."""
    store = SuiteStore(root, suite.name)
    paths: dict[str, Path | str] = {}
    for task in suite.tasks:
        try:
            paths[task.dataset.key] = dataset_path(task.dataset, store.root)
        except DatasetUnavailable as exc:
            paths[task.dataset.key] = str(exc)
    done, jobs, unavailable = [], [], {}
    for cell in cells(suite):
        path = paths[cell.spec.task.dataset.key]
        if isinstance(path, str):
            unavailable[cell.run_id] = path
            continue
        config = cell_config(suite, cell, str(path), store.root)
        if config.label_file and not Path(config.label_file).is_file():
            noisy_labels(config, cell.condition).save(config.label_file)
        state = store.state(cell.run_id, config)
        if state == "done":
            done.append(cell.run_id)
        else:
            out = str(store.run_dir(cell.run_id))
            jobs.append(Job(cell.run_id, config.to_dict(), out, state == "resume"))
    return done, jobs, unavailable


def run(suite: Suite, root: Path, jobs: int = 2) -> int:
    """Run the missing cells (as :func:`pcail.bench.runner.run_suite` does);
    the number that failed."""
    store = SuiteStore(root, suite.name)
    done, todo, unavailable = plan(suite, Path(root))
    for run_id, reason in unavailable.items():
        store.record(run_id, "unavailable", reason=reason)
    print(f"{len(done)} done, {len(todo)} to run, {len(unavailable)} unavailable")
    failed = 0
    if todo:
        with mp.get_context("spawn").Pool(min(jobs, len(todo)), _init_worker) as pool:
            for out in pool.imap_unordered(execute, todo):
                if out["status"] == "done":
                    store.record(out["run_id"], "done", result=out["result"])
                else:
                    failed += 1
                    store.record(
                        out["run_id"],
                        "failed",
                        error=out["error"],
                        traceback=out["traceback"],
                    )
                    print(f"failed: {out['run_id']}: {out['error']}")
    return failed


def scores(suite: Suite, root: Path) -> dict[tuple[str, str, str], list[float]]:
    """Scores of the done cells by ``(dataset, method, condition)``."""
    store = SuiteStore(root, suite.name)
    out: dict[tuple[str, str, str], list[float]] = {}
    for cell in cells(suite):
        config = cell_config(suite, cell, "-", store.root)
        if store.state(cell.run_id, config) != "done":
            continue
        result = store.result(cell.run_id)
        assert result is not None
        key = (cell.spec.task.dataset.key, cell.spec.method, cell.condition.key)
        out.setdefault(key, []).append(float(result["score"]))
    return out


def loss_per_20(by_flip: dict[float, float]) -> float | None:
    """Score lost per 20 % of flipped labels: ``-0.2 * slope`` of the least
    squares line through ``{flip share: IQM}`` (None with fewer than two)."""
    if len(by_flip) < 2:
        return None
    x = np.array(sorted(by_flip))
    y = np.array([by_flip[k] for k in x])
    slope = np.polyfit(x, y, 1)[0]
    return float(-0.2 * slope)


def _cell(s: CellStats | None) -> str:
    if s is None:
        return "not yet measured"
    ci = f" [{s.ci[0]:.1f}, {s.ci[1]:.1f}]" if s.ci else ""
    return f"{s.iqm:.1f}{ci} (n={s.n})"


def report_section(
    suite: Suite, measured: dict[tuple[str, str, str], list[float]]
) -> list[str]:
    """Markdown lines: per task, IQM [CI] per method and condition, and the
    loss per 20 % flipped (module docstring)."""
    lines = [
        "IQM of the score over seeds [95 % bootstrap CI]; *loss per 20 %*: "
        "score points lost per 20 % of the labels flipped (least-squares "
        "slope over 0, 20 and 40 %, times 0.2; positive is a loss).",
        "",
    ]
    flips = [c for c in CONDITIONS if not c.labelers]
    for task in suite.tasks:
        key = task.dataset.key
        lines += [f"### {key} ({task.dataset.env_id})", ""]
        header = [
            "method",
            *(c.key for c in CONDITIONS),
            "loss per 20 % flipped",
        ]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for method in suite.methods:
            stats = {
                c.key: cell_stats(measured[(key, method, c.key)])
                if measured.get((key, method, c.key))
                else None
                for c in CONDITIONS
            }
            by_flip = {
                c.flip: stats[c.key].iqm  # type: ignore[union-attr]
                for c in flips
                if stats[c.key] is not None
            }
            loss = loss_per_20(by_flip)
            row = [
                method,
                *(_cell(stats[c.key]) for c in CONDITIONS),
                "not yet measured" if loss is None else f"{loss:.1f}",
            ]
            lines.append("| " + " | ".join(row) + " |")
        lines.append("")
    return lines


def write_report(suite: Suite, root: Path) -> Path:
    """``<root>/report.md`` with the label-noise section."""
    root = Path(root)
    text = [
        f"# pcail bench: suite `{suite.name}`",
        "",
        suite.description,
        "",
        "## What label noise does to learning",
        "",
        *report_section(suite, scores(suite, root)),
    ]
    root.mkdir(parents=True, exist_ok=True)
    path = root / "report.md"
    path.write_text("\n".join(text) + "\n")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pcail.bench.label_noise")
    parser.add_argument("command", choices=("run", "report", "plan"))
    parser.add_argument("--root", type=Path, required=True)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    if args.command == "run":
        return 1 if run(SUITE, args.root, args.jobs) else 0
    if args.command == "plan":
        rows = [c.run_id for c in cells()]
        print(json.dumps({"cells": len(rows), "first": rows[:8]}, indent=1))
        return 0
    print(write_report(SUITE, args.root))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
