"""GET /paper/cells counts a stored seed only when the bench store calls it done."""

from __future__ import annotations

import statistics
from pathlib import Path

import pytest

from pcail.bench.store import SuiteStore, write_json
from pcail.bench.suites import PAPER_CORE
from pcail.config import METHOD_VERSIONS
from pcail_service.paper_cells import paper_cells

CELL = "pendulum-pngail/pcail/lf200"


def _store(root: Path, scores: dict[int, float], earlier: dict[int, str]) -> None:
    """Seeds of ``CELL`` with results; ``earlier``: seed -> what is out of date."""
    store = SuiteStore(root, PAPER_CORE.name)
    specs = {s.seed: s for s in PAPER_CORE.runs() if s.run_id.startswith(CELL + "/")}
    for seed, score in scores.items():
        spec = specs[seed]
        config = PAPER_CORE.config(spec, "/elsewhere/data.npz").to_dict()
        version = METHOD_VERSIONS.get(spec.method, 1)
        if earlier.get(seed) == "config":
            config["total_timesteps"] = 4096
        if earlier.get(seed) == "method":
            version -= 1
        folder = store.run_dir(spec.run_id)
        write_json(folder / "config.json", config)
        result = {"score": score, "method_version": version, "timesteps": 614400}
        write_json(folder / "result.json", {**result, "wall_s": 300.0})
        store.record(spec.run_id, "done", result=result | {"wall_s": 300.0})


def _cell(root: Path) -> dict:
    return next(c for c in paper_cells({}, root) if c["cell"] == CELL)


def test_only_seeds_the_store_calls_done_are_current(tmp_path: Path) -> None:
    scores = {0: -300.0, 1: -340.0, 2: -310.0, 3: -900.0, 4: -1200.0}
    _store(tmp_path, scores, {3: "config", 4: "method"})
    cell = _cell(tmp_path)
    assert [r["seed"] for r in cell["results"]] == [0, 1, 2]
    assert [r["seed"] for r in cell["earlier_results"]] == [3, 4]
    current = [-300.0, -340.0, -310.0]
    assert cell["score_mean"] == pytest.approx(statistics.fmean(current))
    # the report's spread: the sample standard deviation (ddof=1)
    assert cell["score_std"] == pytest.approx(statistics.stdev(current))
    assert cell["score_std"] != pytest.approx(statistics.pstdev(current))


def test_a_cell_with_only_earlier_results_has_no_current_score(tmp_path: Path) -> None:
    _store(tmp_path, {0: -300.0, 1: -340.0}, {0: "config", 1: "config"})
    cell = _cell(tmp_path)
    assert cell["results"] == [] and cell["score_mean"] is None
    assert [r["score"] for r in cell["earlier_results"]] == [-300.0, -340.0]
