"""Episode ends before and after absorbing states (issue 38), on the stored cells.

Reads ``paper-core``'s cells of the tasks that terminate (the USV task and
Hopper) and the ``episode-ends`` suite's (an absorbing state per end:
``gail+by-end``, ``pcail+by-end``) and writes, per method, the seed mean +-
std of the score, the USV outcome shares and path efficiency, the mean
evaluation episode length and the medians over each run's second half of D
on policy samples, on the policy's absorbing states and on the
demonstrations'. ``--snapshot FILE`` saves those figures of every stored
cell (the "before", taken before its cells are rerun under the new
settings); without it only the cells current under today's settings are
read;
``--before FILE`` puts a saved snapshot beside the store's figures in the
report::

    .venv/bin/python benchmarks/episode_ends.py --snapshot \\
        benchmarks/results/episode_ends/before.json
    .venv/bin/python benchmarks/episode_ends.py \\
        --before benchmarks/results/episode_ends/before.json \\
        --out docs/results/episode-ends.md
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
from collections import defaultdict
from pathlib import Path
from typing import Any

from pcail.bench.records import load_records, run_record
from pcail.bench.store import SuiteStore, read_run_metrics
from pcail.bench.suites import EPISODE_ENDS, PAPER_CORE

ROOT = Path("benchmarks/results/bench/paper-core")
DATASETS = ("usv-operators", "hopper-2iwil")
COLUMNS = (
    ("score", "score"),
    ("success_rate", "success"),
    ("collision_rate", "collision"),
    ("timeout_rate", "timeout"),
    ("path_efficiency", "path efficiency"),
    ("length_mean", "length"),
    ("disc_policy", "D(policy)"),
    ("disc_absorbing", "D(policy's ends)"),
    ("disc_absorbing_demo", "D(demonstrations' ends)"),
)
SECOND_HALF = {
    "disc_policy": "disc/policy_median",
    "disc_absorbing": "disc/absorbing",
    "disc_absorbing_demo": "disc/absorbing_demo",
}
"""Figures read as medians over a run's second half: name -> metric key."""


def _second_half_median(rows: list[dict[str, float]], key: str) -> float:
    values = [r[key] for r in rows[len(rows) // 2 :] if key in r]
    return statistics.median(values) if values else float("nan")


def measure(root: Path, current: bool) -> dict[str, dict[str, list[float]]]:
    """Per ``<dataset>/<method>``: each figure's value per stored seed, of the
    cells done under today's settings or (``current`` False) of every stored
    cell with a final result."""
    out: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    records = {}
    for suite in (PAPER_CORE.subset(datasets=DATASETS), EPISODE_ENDS):
        store = SuiteStore(root, suite.name)
        if current:
            found = load_records(suite, root)
        else:
            finished = [
                spec
                for spec in suite.runs()
                if not (store.result(spec.run_id) or {"stopped": True}).get("stopped")
            ]
            found = [run_record(spec, store) for spec in finished]
        records.update({r.run_id: r for r in found})  # shared cells once
    for record in records.values():
        cell = out[f"{record.dataset}/{record.method}"]
        cell["seed"].append(record.seed)
        cell["score"].append(record.score)
        for name, value in record.task_metrics.items():
            cell[name].append(value)
        rows = read_run_metrics(store.run_dir(record.run_id))
        for name, key in SECOND_HALF.items():
            cell[name].append(_second_half_median(rows, key))
    return {k: dict(v) for k, v in out.items()}


def _cell(values: list[float] | None) -> str:
    values = [v for v in values or () if math.isfinite(v)]
    if not values:
        return "-"
    mean = statistics.fmean(values)
    spread = statistics.stdev(values) if len(values) > 1 else 0.0
    digits = 0 if abs(mean) >= 10 else 2
    return f"{mean:.{digits}f} ± {spread:.{digits}f}"


def report(
    before: dict[str, dict[str, list[float]]], after: dict[str, dict[str, list[float]]]
) -> str:
    """Markdown: one row per dataset, method and side (before / after)."""
    head = ["dataset / method", "side", "seeds", *(label for _, label in COLUMNS)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for key in sorted(set(before) | set(after)):
        for side, figures in (("before", before), ("after", after)):
            cell: dict[str, Any] = figures.get(key, {})
            if not cell:
                continue
            seeds = ",".join(str(int(s)) for s in cell["seed"])
            values = [_cell(cell.get(name)) for name, _ in COLUMNS]
            lines.append("| " + " | ".join([key, side, seeds, *values]) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=ROOT)
    parser.add_argument("--snapshot", type=Path, help="save the store's figures")
    parser.add_argument("--before", type=Path, help="a saved snapshot to compare")
    parser.add_argument("--out", type=Path, help="write the report here")
    args = parser.parse_args()
    figures = measure(args.root, current=not args.snapshot)
    if args.snapshot:
        args.snapshot.parent.mkdir(parents=True, exist_ok=True)
        args.snapshot.write_text(json.dumps(figures, indent=1, sort_keys=True))
    if args.snapshot:
        text = report(figures, {})
    else:
        before = json.loads(args.before.read_text()) if args.before else {}
        text = report(before, figures)
    if args.out:
        args.out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
