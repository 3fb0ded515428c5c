"""The ``paper-core`` suite's cells and their stored results, for the dashboard.

A cell is one (dataset, method, label fraction) of the suite at all its
seeds, named like its run folders without the seed
(``hopper-2iwil/pcail/lf200``). Its config is the suite's own
(:meth:`pcail.bench.suites.Suite.config`) on the registered dataset, tagged
``paper-cell:<cell>`` so that a run's page finds the stored result beside it.
Stored results are the suite's committed store
(``benchmarks/results/bench/paper-core``): a seed counts as a current result
only when :meth:`pcail.bench.store.SuiteStore.state` calls it done, as the
report does (its stored config and method version are the suite's current
ones); a seed the index holds a result of that is not done was made under
earlier settings and is listed apart (``earlier_results``), out of the mean
and spread. The spread is the sample standard deviation (``ddof=1``), the
report's.
"""

from __future__ import annotations

import json
import statistics
from functools import lru_cache
from pathlib import Path
from typing import Any

from pcail.bench.store import SuiteStore
from pcail.bench.suites import PAPER_CORE, RunSpec
from pcail_service.suite_datasets import BENCH_DIR, registry_name

INDEX = BENCH_DIR / "paper-core" / "index.json"
TAG_PREFIX = "paper-cell:"


@lru_cache(maxsize=4)
def _index(path: Path, mtime: float) -> dict[str, Any]:
    runs = json.loads(path.read_text()).get("runs", {})
    return runs if isinstance(runs, dict) else {}


def stored_runs(path: Path = INDEX) -> dict[str, Any]:
    """The suite's stored runs by run id (empty when the store is absent)."""
    if not path.is_file():
        return {}
    return _index(path, path.stat().st_mtime)


def _results(
    stored: dict[str, Any], seeds: list[RunSpec], store: SuiteStore
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """A cell's stored seeds: (current ones, ones made under earlier settings)."""
    current: list[dict[str, Any]] = []
    earlier: list[dict[str, Any]] = []
    for spec in seeds:
        entry = stored.get(spec.run_id) or {}
        result = entry.get("result") or {}
        if entry.get("status") != "done" or not isinstance(result.get("score"), float):
            continue
        done = store.state(spec.run_id, PAPER_CORE.config(spec, "-")) == "done"
        (current if done else earlier).append(
            {
                "seed": spec.seed,
                "score": result["score"],
                "timesteps": int(result.get("timesteps", 0)),
                "wall_s": float(result.get("wall_s", 0.0)),
            }
        )
    return current, earlier


def paper_cells(
    dataset_ids: dict[str, int], root: Path = INDEX.parent
) -> list[dict[str, Any]]:
    """Every cell of ``paper-core`` with its config and stored results.

    Args:
        dataset_ids: Registered dataset names -> ids (a cell whose dataset is
            not registered has ``dataset_id`` None).
        root: The suite's store (its ``index.json`` and run folders).
    """
    store = SuiteStore(root, PAPER_CORE.name)
    stored = stored_runs(store.index_path)
    by_cell: dict[str, list[RunSpec]] = {}
    for run in PAPER_CORE.runs():
        by_cell.setdefault(run.run_id.rsplit("/", 1)[0], []).append(run)
    out = []
    for cell, seeds in by_cell.items():
        spec = min(seeds, key=lambda s: PAPER_CORE.seeds.index(s.seed))
        name = registry_name(spec.task.dataset)
        config = PAPER_CORE.config(spec, name).to_dict()
        config["tags"] = ["paper-core", f"{TAG_PREFIX}{cell}"]
        results, earlier = _results(stored, seeds, store)
        scores = [r["score"] for r in results]
        out.append(
            {
                "cell": cell,
                "method": spec.method,
                "env_id": spec.task.dataset.env_id,
                "dataset_key": spec.task.dataset.key,
                "dataset_title": spec.task.dataset.title,
                "dataset_name": name,
                "dataset_id": dataset_ids.get(name),
                "label_fraction": spec.label_fraction,
                "total_timesteps": spec.task.total_timesteps,
                "iterations": spec.task.iterations,
                "config": config,
                "results": results,
                "earlier_results": earlier,
                "score_mean": statistics.fmean(scores) if scores else None,
                "score_std": statistics.stdev(scores) if len(scores) > 1 else None,
            }
        )
    return out
