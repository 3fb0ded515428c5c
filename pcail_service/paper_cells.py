"""The ``paper-core`` suite's cells and their stored results, for the dashboard.

A cell is one (dataset, method, label fraction) of the suite at all its
seeds, named like its run folders without the seed
(``hopper-2iwil/pcail/lf200``). Its config is the suite's own
(:meth:`pcail.bench.suites.Suite.config`) on the registered dataset, tagged
``paper-cell:<cell>`` so that a run's page finds the stored result beside it.
Stored results are the suite's committed index
(``benchmarks/results/bench/paper-core/index.json``): the finished seeds.
"""

from __future__ import annotations

import json
import statistics
from functools import lru_cache
from pathlib import Path
from typing import Any

from pcail.bench.suites import PAPER_CORE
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


def _results(stored: dict[str, Any], cell: str) -> list[dict[str, Any]]:
    out = []
    for seed in PAPER_CORE.seeds:
        entry = stored.get(f"{cell}/s{seed}") or {}
        result = entry.get("result") or {}
        if entry.get("status") == "done" and isinstance(result.get("score"), float):
            out.append(
                {
                    "seed": seed,
                    "score": result["score"],
                    "timesteps": int(result.get("timesteps", 0)),
                    "wall_s": float(result.get("wall_s", 0.0)),
                }
            )
    return out


def paper_cells(dataset_ids: dict[str, int]) -> list[dict[str, Any]]:
    """Every cell of ``paper-core`` with its config and stored results.

    Args:
        dataset_ids: Registered dataset names -> ids (a cell whose dataset is
            not registered has ``dataset_id`` None).
    """
    stored = stored_runs()
    out = []
    for spec in PAPER_CORE.runs():
        if spec.seed != PAPER_CORE.seeds[0]:
            continue
        cell = spec.run_id.rsplit("/", 1)[0]
        name = registry_name(spec.task.dataset)
        config = PAPER_CORE.config(spec, name).to_dict()
        config["tags"] = ["paper-core", f"{TAG_PREFIX}{cell}"]
        results = _results(stored, cell)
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
                "score_mean": statistics.fmean(scores) if scores else None,
                "score_std": statistics.pstdev(scores) if len(scores) > 1 else None,
            }
        )
    return out
